#pragma once

// The exposure scheduler's modes and configuration: the exposure mode (the
// bracket and the baselines), where the bracket's settings come from (the
// limits mode), and every number of the configuration with its check
// (ranges in scheduler_ranges.h). The scheduler itself is exposure_scheduler.h.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/metering.h"

namespace hdr_stereo::exposure {

enum class ExposureMode { kBracket, kAuto, kFixed, kSweep };
// What a frame was commanded for (ExposureInfo.mode).
enum class FrameRole { kCycle, kProbe, kAuto, kFixed, kSweep };

// Where the bracket's settings come from (exposure_scheduler.h: paper,
// adaptive, full).
enum class LimitsMode { kPaper, kAdaptive, kFull };

// The names of cfg/Camera.cfg's mode and limits.
inline constexpr std::array kExposureModeNames{
    common::EnumName<ExposureMode>{ExposureMode::kBracket, "bracket"},
    common::EnumName<ExposureMode>{ExposureMode::kAuto, "auto"},
    common::EnumName<ExposureMode>{ExposureMode::kFixed, "fixed"},
    common::EnumName<ExposureMode>{ExposureMode::kSweep, "sweep"},
};
inline constexpr std::array kLimitsModeNames{
    common::EnumName<LimitsMode>{LimitsMode::kPaper, "paper"},
    common::EnumName<LimitsMode>{LimitsMode::kAdaptive, "adaptive"},
    common::EnumName<LimitsMode>{LimitsMode::kFull, "full"},
};

// The mode of a kExposureModeNames name; empty if unknown.
std::optional<ExposureMode> parseExposureMode(const std::string& name);
std::string exposureModeName(ExposureMode mode);
// The limits mode of a kLimitsModeNames name; empty if unknown.
std::optional<LimitsMode> parseLimitsMode(const std::string& name);
std::string limitsModeName(LimitsMode mode);

struct SchedulerConfig {
  ExposureMode mode = ExposureMode::kBracket;
  CyclePatternType pattern = CyclePatternType::kRampUpDown;
  int n_exposures = 5;               // nE
  double probe_period_s = 5.0;       // probe start to probe start [s]
  int probe_settings = 8;            // settings per probe over the full range
  double settle_time_s = 0.2;        // command to first usable frame [s]
  double threshold_fraction = 0.25;  // of the best N
  uint32_t min_valid_count = 200;    // absolute threshold floor [pixels]
  double sample_timeout_s = 1.0;     // N of a probe arriving later than this after its last
                                     // sample frame counts as missing [s]
  double fixed_setting = 50.0;       // fixed mode [0..100]
  // Grey-world target, fraction of the output's full scale: 0.18 (the
  // default) is a grey card's reflectance; a camera's exposure control aims
  // its metered level at mid-grey of the output, about 0.5.
  double auto_target = 0.18;
  Metering auto_metering = Metering::kAverage;  // how auto meters a frame (metering.h)
  int sweep_settings = 11;                      // settings per sweep over the full range
  double response_delay_s = 0.2;  // the camera's: command to first frame taken with it [s]
  // True when response_delay_s is the camera's own (the simulator's, or
  // configured); false when it is only assumed, so adaptive probes settle.
  bool response_delay_known = true;
  LimitsMode limits = LimitsMode::kAdaptive;
  // Adaptive: probe now when a cycle setting's N falls below (1 - reprobe_drop)
  // of its recent level; 0 probes on the period only [0..1].
  double reprobe_drop = 0.3;
};

// Empty if usable, else the first field out of range, with its range.
std::string validate(const SchedulerConfig& config);

}  // namespace hdr_stereo::exposure
