#pragma once

// Disparity quality against ground truth, and the OpenCV StereoBM baseline the
// matcher is compared with (valid fraction and bad-2 rate, the Middlebury way).

#include <opencv2/core.hpp>

#include <string>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

struct DisparityQuality {
  int total = 0;        // pixels [pixels]
  int valid = 0;        // pixels with a disparity [pixels]
  int valid_known = 0;  // valid pixels whose ground truth is known [pixels]
  int bad = 0;          // of those, further than the threshold from the truth [pixels]
  double valid_fraction() const { return total > 0 ? static_cast<double>(valid) / total : 0.0; }
  double bad_rate() const { return valid_known > 0 ? static_cast<double>(bad) / valid_known : 0.0; }
};

// disparity: CV_32FC1, NaN invalid; truth: CV_32FC1 [pixels], 0 = unknown.
DisparityQuality evaluateDisparity(const cv::Mat& disparity, const cv::Mat& truth,
                                   double bad_threshold_px = 2.0);

// cv::StereoBM with the matcher's window, range, prefilter, texture, uniqueness
// and speckle settings (speckle_range converted to StereoBM's 1/16 pixels), its
// output as CV_32FC1 with NaN where StereoBM marks no match.
cv::Mat stereoBmDisparity(const cv::Mat& left, const cv::Mat& right, const MatcherParams& params);

// Middlebury ground truth as stored in ../shared/data/middlebury: 8-bit,
// value = scale x disparity, 0 = unknown. Returns CV_32FC1 disparity [pixels].
cv::Mat readMiddleburyTruth(const std::string& path, double scale = 3.0);

}  // namespace hdr_stereo::stereo
