#include "hdr_stereo/stereo/rectification.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::stereo {

namespace {
template <typename M>
bool allFinite(const M& m) {
  for (int i = 0; i < M::rows * M::cols; ++i) {
    if (!std::isfinite(m.val[i])) return false;
  }
  return true;
}
}  // namespace

std::string EyeCalibration::validate() const {
  std::ostringstream error;
  if (size.width <= 0 || size.height <= 0) {
    error << "image size " << size.width << "x" << size.height << " must be positive";
  } else if (!allFinite(K) || !(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) {
    error << "K must be finite with positive focal lengths";
  } else if (!allFinite(R) || std::abs(cv::determinant(cv::Mat(R)) - 1.0) > 1e-3) {
    error << "R must be a finite rotation (det 1)";
  } else if (!allFinite(P) || !(P(0, 0) > 0.0) || !(P(1, 1) > 0.0)) {
    error << "P must be finite with positive focal lengths";
  } else {
    for (double d : D) {
      if (!std::isfinite(d)) {
        error << "D must be finite";
        break;
      }
    }
  }
  return error.str();
}

bool EyeCalibration::operator==(const EyeCalibration& other) const {
  return size == other.size && K == other.K && D == other.D && R == other.R && P == other.P;
}

void Rectifier::setCalibration(const EyeCalibration& calibration) {
  if (hasCalibration() && calibration == calibration_) return;
  const std::string error = calibration.validate();
  if (!error.empty()) throw std::invalid_argument("rectification: " + error);
  // The rectified camera is the left 3x3 of P (its Tx only shifts the other eye).
  const cv::Matx33d new_camera = calibration.P.get_minor<3, 3>(0, 0);
  cv::initUndistortRectifyMap(cv::Mat(calibration.K), calibration.D, cv::Mat(calibration.R),
                              cv::Mat(new_camera), calibration.size, CV_32FC1, map_x_, map_y_);
  calibration_ = calibration;
}

void Rectifier::rectify(const cv::Mat& raw, cv::Mat& rectified) const {
  if (!hasCalibration()) throw std::invalid_argument("rectification: no calibration yet");
  if (raw.size() != calibration_.size) {
    std::ostringstream error;
    error << "rectification: image is " << raw.cols << "x" << raw.rows << ", calibration is "
          << calibration_.size.width << "x" << calibration_.size.height;
    throw std::invalid_argument(error.str());
  }
  cv::remap(raw, rectified, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

}  // namespace hdr_stereo::stereo
