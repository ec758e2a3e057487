// camera_node: the stereo camera driver. Foundation version: publishes the
// rectified camera_info of the configured rig at the frame rate.
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/parameters.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "camera_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    const int width = hdr_stereo_ros::boundedParam(pnh, "width", 640, 16, 4096, "pixels");
    const int height = hdr_stereo_ros::boundedParam(pnh, "height", 480, 16, 4096, "pixels");
    const double rate = hdr_stereo_ros::boundedParam(pnh, "frame_rate", 25.0, 0.1, 240.0, "Hz");
    const std::string frame_id = pnh.param<std::string>("frame_id", "stereo_optical");
    const auto model = hdr_stereo::StereoCameraModel::reference(width, height);

    auto left_pub = nh.advertise<sensor_msgs::CameraInfo>("left/camera_info", 1);
    auto right_pub = nh.advertise<sensor_msgs::CameraInfo>("right/camera_info", 1);
    auto left = hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kLeft, frame_id);
    auto right = hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kRight, frame_id);
    ros::Rate loop(rate);
    while (ros::ok()) {
      left.header.stamp = right.header.stamp = ros::Time::now();
      left_pub.publish(left);
      right_pub.publish(right);
      ros::spinOnce();
      loop.sleep();
    }
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("%s", error.what());
    return 1;
  }
  return 0;
}
