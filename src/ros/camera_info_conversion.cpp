#include "hdr_stereo/ros/camera_info_conversion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo_ros {

sensor_msgs::CameraInfo toCameraInfo(const hdr_stereo::StereoCameraModel& model, Eye eye,
                                     const std::string& frame_id) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame_id;
  info.width = model.width;
  info.height = model.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {model.fx, 0.0, model.cx, 0.0, model.fy, model.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  const double tx = eye == Eye::kRight ? -model.fx * model.baseline_m : 0.0;
  info.P = {model.fx, 0.0, model.cx, tx, 0.0, model.fy, model.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

hdr_stereo::StereoCameraModel fromCameraInfo(const sensor_msgs::CameraInfo& left,
                                             const sensor_msgs::CameraInfo& right) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("inconsistent stereo camera_info: " + what);
  };
  if (left.width != right.width || left.height != right.height) {
    std::ostringstream what;
    what << "left is " << left.width << "x" << left.height << ", right is " << right.width << "x"
         << right.height;
    fail(what.str());
  }
  const double fx = left.P[0];
  if (!(fx > 0.0) || std::abs(right.P[0] - fx) > 1e-6 * fx) {
    fail("left and right P[0] (fx) must be equal and positive (rectified pair)");
  }
  hdr_stereo::StereoCameraModel model;
  model.width = static_cast<int>(left.width);
  model.height = static_cast<int>(left.height);
  model.fx = fx;
  model.fy = left.P[5];
  model.cx = left.P[2];
  model.cy = left.P[6];
  // Tx of the right eye relative to the left one.
  model.baseline_m = -(right.P[3] - left.P[3]) / fx;
  const std::string error = model.validate();
  if (!error.empty()) fail(error + " (baseline from right P[3] = -fx * baseline)");
  return model;
}

}  // namespace hdr_stereo_ros
