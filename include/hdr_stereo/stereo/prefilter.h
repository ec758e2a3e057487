#pragma once

// The block matcher's prefilter: a bounded, zero-centred response that removes
// brightness offsets between the two eyes (exposure, vignetting) before SAD.

#include <opencv2/core.hpp>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

// dst = clamp(response, -cap, cap) + cap as CV_8UC1 (so cap is "no response").
// src: CV_8UC1. rows [row_begin, row_end) only (dst must be allocated).
void prefilterRows(const cv::Mat& src, Prefilter kind, int prefilter_size, int cap, int row_begin,
                   int row_end, cv::Mat& dst);

// The whole image, in parallel row stripes.
void prefilter(const cv::Mat& src, Prefilter kind, int prefilter_size, int cap, cv::Mat& dst);

// 1 where src <= black_level or src >= saturation_level, else 0 (CV_8UC1).
void clippedMask(const cv::Mat& src, int black_level, int saturation_level, cv::Mat& dst);
// Rows [row_begin, row_end) of the same (dst allocated).
void clippedMaskRows(const cv::Mat& src, int black_level, int saturation_level, int row_begin,
                     int row_end, cv::Mat& dst);

}  // namespace hdr_stereo::stereo
