#pragma once

// The camera_info pair camera_node publishes. The simulator's rectified model
// is exact; a real pair is calibrated per eye through camera_info_manager (one
// URL each), falling back to the backend's model, with a warning, when a
// calibration is missing.

#include <camera_info_manager/camera_info_manager.h>
#include <ros/node_handle.h>
#include <sensor_msgs/CameraInfo.h>

#include <memory>
#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo_ros {

class StereoCameraInfo {
 public:
  // From the model only (simulator).
  StereoCameraInfo(const hdr_stereo::StereoCameraModel& model, const std::string& frame_id);
  // From calibration URLs (either may be empty), advertising set_camera_info
  // under left/ and right/ of `nh`.
  StereoCameraInfo(const ros::NodeHandle& nh, const hdr_stereo::StereoCameraModel& model,
                   const std::string& frame_id, const std::string& left_url,
                   const std::string& right_url);

  // The infos for images of `width` x `height` (the model's, or a calibration
  // of that size), stamped.
  sensor_msgs::CameraInfo left(const ros::Time& stamp, int width, int height);
  sensor_msgs::CameraInfo right(const ros::Time& stamp, int width, int height);

 private:
  sensor_msgs::CameraInfo info(camera_info_manager::CameraInfoManager* manager,
                               const sensor_msgs::CameraInfo& fallback, const char* eye,
                               const ros::Time& stamp, int width, int height);

  std::string frame_id_;
  sensor_msgs::CameraInfo left_model_;
  sensor_msgs::CameraInfo right_model_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> left_manager_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> right_manager_;
  bool warned_[2] = {false, false};  // left, right
};

}  // namespace hdr_stereo_ros
