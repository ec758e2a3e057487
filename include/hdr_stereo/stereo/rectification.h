#pragma once

// Rectification of raw images from their calibration (the CameraInfo K, D, R, P
// of each eye), for pairs that arrive unrectified; the maps are cached until
// the calibration changes.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace hdr_stereo::stereo {

struct EyeCalibration {
  cv::Size size;          // raw image size [pixels]
  cv::Matx33d K;          // raw camera matrix [pixels]
  std::vector<double> D;  // plumb_bob / rational_polynomial coefficients
  cv::Matx33d R;          // rectifying rotation
  cv::Matx34d P;          // rectified projection [pixels]
  // Empty when usable, else what is wrong (non-finite or degenerate entries).
  std::string validate() const;
  bool operator==(const EyeCalibration& other) const;
};

class Rectifier {
 public:
  // Throws std::invalid_argument when calibration.validate() fails.
  void setCalibration(const EyeCalibration& calibration);
  bool hasCalibration() const { return !map_x_.empty(); }
  // raw: of the calibration's size; throws std::invalid_argument otherwise.
  void rectify(const cv::Mat& raw, cv::Mat& rectified) const;

 private:
  EyeCalibration calibration_;
  cv::Mat map_x_, map_y_;
};

}  // namespace hdr_stereo::stereo
