// stereo_node: SAD block matching with texture confidence on a stereo pair; a
// drop-in for stereo_image_proc's disparity + point_cloud2 nodelets. The node
// is src/nodes/stereo/stereo.h (also the hdr_stereo/stereo nodelet); topics
// and parameters are listed there.
#include <ros/ros.h>

#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"
#include "stereo/stereo.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "stereo_node");
  hdr_stereo_ros::keepFrameBuffersMapped();
  // Outlive the try block: destroying the last handle shuts ROS (and its
  // logging) down, and the error below must still be printed.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    hdr_stereo_ros::Stereo node(nh, pnh);
    ros::spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("stereo_node: %s", error.what());
    return 1;
  }
  return 0;
}
