#pragma once

// Disparity image -> organised 3-D points through the stereo camera model.

#include <opencv2/core.hpp>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo::stereo {

// CV_32FC3 of (x, y, z) in the left optical frame [m], one per pixel; NaN where
// the disparity is invalid (NaN) or not positive (point at or beyond infinity),
// and where a coordinate would not fit a float (an absurd but finite model,
// fx = 1e300): no point is ever inf.
// disparity: CV_32FC1 of the model's size [pixels]. Throws std::invalid_argument.
cv::Mat reprojectTo3d(const cv::Mat& disparity, const StereoCameraModel& model);

}  // namespace hdr_stereo::stereo
