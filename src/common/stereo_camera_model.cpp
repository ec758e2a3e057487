#include "hdr_stereo/common/stereo_camera_model.h"

#include <cmath>
#include <sstream>

namespace hdr_stereo {

namespace {
constexpr double kReferenceFocalLengthM = 8e-3;
constexpr double kReferencePixelPitchM = 6e-6;
constexpr int kReferenceWidth = 640;
constexpr double kReferenceBaselineM = 0.09;
}  // namespace

StereoCameraModel StereoCameraModel::reference(int width, int height) {
  StereoCameraModel model;
  model.width = width;
  model.height = height;
  const double pitch = kReferencePixelPitchM * kReferenceWidth / width;
  model.fx = kReferenceFocalLengthM / pitch;
  model.fy = model.fx;
  model.cx = (width - 1) / 2.0;
  model.cy = (height - 1) / 2.0;
  model.baseline_m = kReferenceBaselineM;
  return model;
}

Eigen::Vector3d StereoCameraModel::reproject(double u, double v, double disparity) const {
  const double z = depthFromDisparity(disparity);
  return {(u - cx) * z / fx, (v - cy) * z / fy, z};
}

Eigen::Vector2d StereoCameraModel::project(const Eigen::Vector3d& point) const {
  return {fx * point.x() / point.z() + cx, fy * point.y() / point.z() + cy};
}

std::string StereoCameraModel::validate() const {
  std::ostringstream error;
  if (width <= 0 || height <= 0) {
    error << "image size " << width << "x" << height << " must be positive";
  } else if (!(std::isfinite(fx) && fx > 0.0) || !(std::isfinite(fy) && fy > 0.0)) {
    error << "focal length fx=" << fx << " fy=" << fy << " must be finite and > 0";
  } else if (!std::isfinite(cx) || !std::isfinite(cy)) {
    error << "principal point cx=" << cx << " cy=" << cy << " must be finite";
  } else if (!(std::isfinite(baseline_m) && baseline_m > 0.0)) {
    error << "baseline " << baseline_m << " m must be finite and > 0";
  }
  return error.str();
}

}  // namespace hdr_stereo
