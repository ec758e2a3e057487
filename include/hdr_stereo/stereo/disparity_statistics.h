#pragma once

// Per-frame statistics of a disparity image: the paper's two metrics (number of
// valid disparities, mean confidence) plus the fraction and processing time.

#include <cstdint>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

struct DisparityStatistics {
  uint32_t valid_count = 0;            // pixels with a valid disparity [pixels]
  uint32_t total_count = 0;            // pixels in the image [pixels]
  double valid_fraction = 0.0;         // valid_count / total_count [0..1]
  double mean_confidence = 0.0;        // over all pixels [confidence units]
  double mean_valid_confidence = 0.0;  // over valid pixels [confidence units]
  double processing_time_s = 0.0;      // wall time of matching [s], as given
};

DisparityStatistics computeStatistics(const DisparityImage& image, double processing_time_s = 0.0);

}  // namespace hdr_stereo::stereo
