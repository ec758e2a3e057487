#pragma once

// The allowed range of every number of the exposure scheduler's
// configuration: validate(SchedulerConfig) checks against these, and
// cfg/Camera.cfg declares the same (test_parameter_ranges compares them).

#include <vector>

#include "hdr_stereo/common/parameter_range.h"
#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure::ranges {

using common::ParameterRange;

inline constexpr ParameterRange kNExposures{"n_exposures", 1, 16};
inline constexpr ParameterRange kProbePeriod{"probe_period", 0.5, 600.0};  // [s]
inline constexpr ParameterRange kProbeSettings{"probe_settings", 3, 32};
inline constexpr ParameterRange kSettleTime{"settle_time", 0.0, 2.0};  // [s]
inline constexpr ParameterRange kThresholdFraction{"threshold_fraction", 0.0, 1.0};
inline constexpr ParameterRange kMinValidCount{"min_valid_count", 0, 10000000};  // [pixels]
inline constexpr ParameterRange kSampleTimeout{"sample_timeout", 0.0, 60.0};     // [s]
inline constexpr ParameterRange kFixedSetting{"fixed_setting", kMinSetting, kMaxSetting};
inline constexpr ParameterRange kSweepSettings{"sweep_settings", 2, 101};
inline constexpr ParameterRange kAutoTarget{"auto_target", 0.01, 0.9};
inline constexpr ParameterRange kReprobeDrop{"reprobe_drop", 0.0, 1.0};
// Not a parameter of the node: the camera backend measures or assumes it.
inline constexpr ParameterRange kResponseDelay{"response_delay", 0.0, 10.0};  // [s]

// The ranges cfg/Camera.cfg declares too.
inline std::vector<ParameterRange> cameraConfigRanges() {
  return {kReprobeDrop,  kNExposures,        kProbePeriod,   kProbeSettings,
          kSettleTime,   kThresholdFraction, kMinValidCount, kSampleTimeout,
          kFixedSetting, kSweepSettings,     kAutoTarget};
}

}  // namespace hdr_stereo::exposure::ranges
