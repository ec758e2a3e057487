// camera_node: the stereo camera driver with exposure bracketing and limit
// probing (backends sim and dc1394). See src/nodes/camera/camera_driver.h.
#include <ros/ros.h>

#include "camera/camera_driver.h"
#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "camera_node");
  hdr_stereo_ros::keepFrameBuffersMapped();
  // Outlives the driver: the last NodeHandle's end shuts ROS (and its logging)
  // down, which would swallow the message of a rejected parameter.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    hdr_stereo_ros::CameraDriver driver(nh, pnh);
    driver.spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("%s", error.what());
    return 1;
  }
  return 0;
}
