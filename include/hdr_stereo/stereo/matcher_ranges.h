#pragma once

// The allowed range of every number of the matcher's parameters and the rules
// beyond a range (odd windows, disparities a multiple of 16, the 16-bit SAD's
// bound on the prefilter cap), in one place: MatcherParams::validate() checks
// them, the stereo node's reconfigure adjusts to them, and cfg/Stereo.cfg
// declares the same ranges (test_parameter_ranges compares them). Names are
// the node's (cfg/Stereo.cfg): window_size is correlation_window_size,
// num_disparities is disparity_range.

#include <algorithm>
#include <vector>

#include "hdr_stereo/common/parameter_range.h"

namespace hdr_stereo::stereo::ranges {

using common::ParameterRange;

inline constexpr ParameterRange kPrefilterType{"prefilter_type", 0, 1};
inline constexpr ParameterRange kPrefilterSize{"prefilter_size", 5, 255};       // odd [pixels]
inline constexpr ParameterRange kPrefilterCap{"prefilter_cap", 1, 63};          // [grey levels]
inline constexpr ParameterRange kWindowSize{"correlation_window_size", 5, 21};  // odd [pixels]
inline constexpr ParameterRange kMinDisparity{"min_disparity", -128, 128};      // [pixels]
// A multiple of kDisparityStep [pixels].
inline constexpr ParameterRange kNumDisparities{"disparity_range", 16, 256};
inline constexpr ParameterRange kTextureThreshold{"texture_threshold", 0, 10000};
inline constexpr ParameterRange kUniquenessRatio{"uniqueness_ratio", 0.0, 100.0};  // [%]
inline constexpr ParameterRange kSpeckleSize{"speckle_size", 0, 1000};             // [pixels]
inline constexpr ParameterRange kSpeckleRange{"speckle_range", 0.0, 32.0};         // [pixels]
inline constexpr ParameterRange kLeftRightMaxDiff{"left_right_max_diff", 0, 16};   // [pixels]
// At most num_disparities too [pixels].
inline constexpr ParameterRange kMinBorderDisparities{"min_border_disparities", 2, 256};
inline constexpr ParameterRange kBlackLevel{"black_level", -1, 254};  // -1: none
// Above black_level too; 256: none [grey levels].
inline constexpr ParameterRange kSaturationLevel{"saturation_level", 1, 256};
inline constexpr ParameterRange kMaxClippedFraction{"max_clipped_fraction", 0.0, 1.0};
// Not a parameter of the node (it takes its thread count from the machine).
inline constexpr ParameterRange kThreads{"threads", 0, 64};

// The ranges cfg/Stereo.cfg declares too.
inline std::vector<ParameterRange> stereoConfigRanges() {
  return {kPrefilterType, kPrefilterSize,   kPrefilterCap,      kWindowSize,
          kMinDisparity,  kNumDisparities,  kTextureThreshold,  kUniquenessRatio,
          kSpeckleSize,   kSpeckleRange,    kLeftRightMaxDiff,  kMinBorderDisparities,
          kBlackLevel,    kSaturationLevel, kMaxClippedFraction};
}

// Disparities are searched in blocks of this many (the SAD kernel's vectors
// and StereoBM's rule): num_disparities is a multiple of it.
inline constexpr int kDisparityStep = 16;
// Costs are int16: the largest window SAD, window^2 x 2 cap, must stay below 2^15.
inline constexpr int kMaxWindowSad = 32767;

// Window sizes (correlation and prefilter) are odd: the window has a centre pixel.
constexpr bool isOddWindow(int size) {
  return size % 2 == 1;
}
constexpr bool isDisparityMultiple(int num_disparities) {
  return num_disparities % kDisparityStep == 0;
}
// The multiple of kDisparityStep at or below `num_disparities`, at least one step.
constexpr int disparityMultipleBelow(int num_disparities) {
  return std::max(kDisparityStep, num_disparities / kDisparityStep * kDisparityStep);
}
// The largest prefilter cap whose window SAD fits the int16 costs.
constexpr int maxPrefilterCap(int window_size) {
  return kMaxWindowSad / (2 * window_size * window_size);
}

}  // namespace hdr_stereo::stereo::ranges
