#pragma once

// The inner loop of the block matcher (private to src/stereo): OpenCV StereoBM's
// incremental SAD. Per disparity, column sums of |L - R| over the window's rows
// are kept for every column and moved down one row by adding the new row and
// subtracting the old one; the window SAD slides along the row the same way.
// Costs are int16 arrays indexed k = 0..D-1 for disparity d = min + D - 1 - k,
// so that for a left column x the right pixels x - d are contiguous in k.

#include <opencv2/core.hpp>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

struct SadKernelConfig {
  SadKernel kernel = SadKernel::kAuto;  // resolved by resolveSadKernel before the bands run
  int window_size = 15;
  int min_disparity = 0;
  int num_disparities = 64;  // multiple of 16
  int cap = 31;              // prefilter cap: "no response" value of the prefiltered images
  double texture_threshold = 10.0;
  double uniqueness_ratio = 15.0;  // [%]
  bool left_right_check = false;
  int left_right_max_diff = 1;
  bool subpixel = true;
  int max_clipped_count = 0;   // confidence 0 when more window pixels are clipped
  bool border_search = false;  // match left-border columns over the disparities that fit
  int min_border_disparities = 16;
};

// Rows [row_begin, row_end) of disparity16 (CV_16SC1, 16 x disparity, invalid =
// 16 * (min_disparity - 1), as StereoBM) and confidence (CV_32FC1). The rows must
// lie in [h, height - h), h = window_size / 2. left: prefiltered left (CV_8UC1);
// right_padded: prefiltered right with pad_left columns of `cap` on its left and
// enough on its right (see BlockMatcher); clipped: 0/1 clipped-pixel mask of the left.
void matchRowBand(const SadKernelConfig& config, const cv::Mat& left, const cv::Mat& right_padded,
                  int pad_left, const cv::Mat& clipped, int row_begin, int row_end,
                  cv::Mat& disparity16, cv::Mat& confidence);

}  // namespace hdr_stereo::stereo
