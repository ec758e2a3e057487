// mapper_node: fuses stereo point clouds (points2) into a log-odds OctoMap in
// the world frame through tf2 poses; see src/nodes/mapper/mapper.h.
#include <ros/ros.h>

#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"
#include "mapper/mapper.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mapper_node");
  hdr_stereo_ros::keepFrameBuffersMapped();
  // Outlive the try block: destroying the last handle shuts ROS (and its
  // logging) down, and the error below must still be printed.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    hdr_stereo_ros::Mapper mapper(nh, pnh);
    ros::spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("%s", error.what());
    return 1;
  } catch (const hdr_stereo::mapping::MapFileError& error) {
    ROS_FATAL("parameter ~map_file: %s", error.what());
    return 1;
  }
  return 0;
}
