// soak_monitor as a node (src/nodes/soak/soak_monitor.h): scripts/soak's
// measuring node beside the pipeline's three processes (soak.launch nodelets:=false).
#include <ros/ros.h>

#include "hdr_stereo/ros/parameters.h"
#include "soak/soak_monitor.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "soak_monitor");
  try {
    hdr_stereo_ros::soak::SoakMonitor monitor(ros::NodeHandle(), ros::NodeHandle("~"), false);
    ros::spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("soak_monitor: %s", error.what());
    return 1;
  }
  return 0;
}
