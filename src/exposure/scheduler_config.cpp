#include "hdr_stereo/exposure/scheduler_config.h"

#include "hdr_stereo/exposure/scheduler_ranges.h"

namespace hdr_stereo::exposure {

std::optional<LimitsMode> parseLimitsMode(const std::string& name) {
  if (name == "paper") return LimitsMode::kPaper;
  if (name == "adaptive") return LimitsMode::kAdaptive;
  if (name == "full") return LimitsMode::kFull;
  return std::nullopt;
}

std::string limitsModeName(LimitsMode mode) {
  switch (mode) {
    case LimitsMode::kPaper:
      return "paper";
    case LimitsMode::kAdaptive:
      return "adaptive";
    case LimitsMode::kFull:
      return "full";
  }
  return "unknown";
}

std::optional<ExposureMode> parseExposureMode(const std::string& name) {
  if (name == "bracket") return ExposureMode::kBracket;
  if (name == "auto") return ExposureMode::kAuto;
  if (name == "fixed") return ExposureMode::kFixed;
  if (name == "sweep") return ExposureMode::kSweep;
  return std::nullopt;
}

std::string exposureModeName(ExposureMode mode) {
  switch (mode) {
    case ExposureMode::kBracket:
      return "bracket";
    case ExposureMode::kAuto:
      return "auto";
    case ExposureMode::kFixed:
      return "fixed";
    case ExposureMode::kSweep:
      return "sweep";
  }
  return "unknown";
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
