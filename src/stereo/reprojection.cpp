#include "hdr_stereo/stereo/reprojection.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hdr_stereo::stereo {

cv::Mat reprojectTo3d(const cv::Mat& disparity, const StereoCameraModel& model) {
  if (disparity.type() != CV_32FC1) {
    throw std::invalid_argument("reprojection: disparity must be CV_32FC1");
  }
  if (disparity.cols != model.width || disparity.rows != model.height) {
    throw std::invalid_argument("reprojection: disparity size differs from the camera model");
  }
  const std::string error = model.validate();
  if (!error.empty()) throw std::invalid_argument("reprojection: camera model: " + error);
  cv::Mat points(disparity.size(), CV_32FC3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  constexpr double kMaxCoordinate = std::numeric_limits<float>::max();
  // Same formulae as StereoCameraModel::reproject, hoisted per row.
  const double depth_scale = model.fx * model.baseline_m;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    cv::Vec3f* out = points.ptr<cv::Vec3f>(v);
    const double y_over_z = (v - model.cy) / model.fy;
    for (int u = 0; u < disparity.cols; ++u) {
      if (!(d[u] > 0.0f)) {
        out[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      const double z = depth_scale / d[u];
      const double x = (u - model.cx) * z / model.fx;
      const double y = y_over_z * z;
      // An absurd but finite model (fx = 1e300) gives depths no float holds:
      // never published as inf, the point is invalid (NaN) as without disparity.
      if (!(std::abs(x) <= kMaxCoordinate && std::abs(y) <= kMaxCoordinate &&
            std::abs(z) <= kMaxCoordinate)) {
        out[u] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      out[u] = cv::Vec3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  return points;
}

}  // namespace hdr_stereo::stereo
