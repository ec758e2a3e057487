#include "hdr_stereo/exposure/scheduler_config.h"

#include "hdr_stereo/exposure/scheduler_ranges.h"

namespace hdr_stereo::exposure {

std::optional<LimitsMode> parseLimitsMode(const std::string& name) {
  return common::findEnum(kLimitsModeNames, name);
}

std::string limitsModeName(LimitsMode mode) {
  return common::enumName(kLimitsModeNames, mode);
}

std::optional<ExposureMode> parseExposureMode(const std::string& name) {
  return common::findEnum(kExposureModeNames, name);
}

std::string exposureModeName(ExposureMode mode) {
  return common::enumName(kExposureModeNames, mode);
}

std::string validate(const SchedulerConfig& c) {
  using common::outsideRange;
  for (const std::string& error : {outsideRange(ranges::kNExposures, c.n_exposures),
                                   outsideRange(ranges::kProbePeriod, c.probe_period_s),
                                   outsideRange(ranges::kProbeSettings, c.probe_settings),
                                   outsideRange(ranges::kSettleTime, c.settle_time_s),
                                   outsideRange(ranges::kThresholdFraction, c.threshold_fraction),
                                   outsideRange(ranges::kMinValidCount, c.min_valid_count),
                                   outsideRange(ranges::kSampleTimeout, c.sample_timeout_s),
                                   outsideRange(ranges::kFixedSetting, c.fixed_setting),
                                   outsideRange(ranges::kAutoTarget, c.auto_target),
                                   outsideRange(ranges::kSweepSettings, c.sweep_settings),
                                   outsideRange(ranges::kResponseDelay, c.response_delay_s),
                                   outsideRange(ranges::kReprobeDrop, c.reprobe_drop)}) {
    if (!error.empty()) return error;
  }
  return "";
}

}  // namespace hdr_stereo::exposure
