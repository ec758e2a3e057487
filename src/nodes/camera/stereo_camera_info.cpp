#include "stereo_camera_info.h"

#include <ros/console.h>

#include <sys/stat.h>

#include <cerrno>

#include "hdr_stereo/common/regular_file.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

namespace {

// camera_info_manager reads a file:// calibration with an ifstream: a FIFO
// would block the node's start, a device be read without end. One that is
// there must be a regular file of at most 1 MiB (a calibration is ~1 KB);
// a missing one is camera_info_manager's to report (it then publishes none).
void checkCalibrationFile(const char* eye, const std::string& url) {
  const std::string scheme = "file://";
  if (url.compare(0, scheme.size(), scheme) != 0) return;
  const std::string path = url.substr(scheme.size());
  struct stat info;
  if (::stat(path.c_str(), &info) != 0 && errno == ENOENT) return;
  try {
    hdr_stereo::readRegularFile(path, std::size_t{1} << 20, "calibration file");
  } catch (const hdr_stereo::FileReadError& error) {
    throw hdr_stereo_ros::ParameterError(std::string("parameter ~") + eye + "_camera_info_url = '" +
                                         url + "': " + error.what());
  }
}

}  // namespace

StereoCameraInfo::StereoCameraInfo(const hdr_stereo::StereoCameraModel& model,
                                   const std::string& frame_id)
    : frame_id_(frame_id),
      left_model_(hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kLeft, frame_id)),
      right_model_(hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kRight, frame_id)) {}

StereoCameraInfo::StereoCameraInfo(const ros::NodeHandle& nh,
                                   const hdr_stereo::StereoCameraModel& model,
                                   const std::string& frame_id, const std::string& left_url,
                                   const std::string& right_url)
    : StereoCameraInfo(model, frame_id) {
  checkCalibrationFile("left", left_url);
  checkCalibrationFile("right", right_url);
  left_manager_ = std::make_unique<camera_info_manager::CameraInfoManager>(
      ros::NodeHandle(nh, "left"), "left", left_url);
  right_manager_ = std::make_unique<camera_info_manager::CameraInfoManager>(
      ros::NodeHandle(nh, "right"), "right", right_url);
}

sensor_msgs::CameraInfo StereoCameraInfo::info(camera_info_manager::CameraInfoManager* manager,
                                               const sensor_msgs::CameraInfo& fallback,
                                               const char* eye, const ros::Time& stamp, int width,
                                               int height) {
  sensor_msgs::CameraInfo result = fallback;
  if (manager && manager->isCalibrated()) {
    result = manager->getCameraInfo();
    if (static_cast<int>(result.width) != width || static_cast<int>(result.height) != height) {
      ROS_WARN_THROTTLE(10.0, "%s calibration is for %ux%u images, the camera gives %dx%d", eye,
                        result.width, result.height, width, height);
    }
  } else if (manager && !warned_[manager == left_manager_.get() ? 0 : 1]) {
    ROS_WARN(
        "no calibration for the %s camera (~%s_camera_info_url): publishing the reference "
        "rig's rectified model",
        eye, eye);
    warned_[manager == left_manager_.get() ? 0 : 1] = true;
  }
  result.header.stamp = stamp;
  result.header.frame_id = frame_id_;
  return result;
}

sensor_msgs::CameraInfo StereoCameraInfo::left(const ros::Time& stamp, int width, int height) {
  return info(left_manager_.get(), left_model_, "left", stamp, width, height);
}

sensor_msgs::CameraInfo StereoCameraInfo::right(const ros::Time& stamp, int width, int height) {
  return info(right_manager_.get(), right_model_, "right", stamp, width, height);
}

}  // namespace hdr_stereo_ros
