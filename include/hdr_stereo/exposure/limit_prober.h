#pragma once

// The limit prober's decision (paper, section IV-A and Fig. 2): from the number
// N of valid disparities at each probe setting, the exposure limits are the
// outermost settings whose N reaches a threshold (a fraction of the best N, and
// at least an absolute floor), refined between probe points by interpolating
// where N crosses the threshold. Missing or late N keeps the previous limits;
// no setting reaching the threshold falls back to the full range.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/exposure/exposure_limits.h"

namespace hdr_stereo::exposure {

struct ProbeSample {
  double setting = 0.0;
  std::optional<uint32_t> valid_count;  // N; empty when it did not arrive in time
};

struct ProbeResult {
  std::vector<ProbeSample> samples;  // ascending settings (an adaptive probe's second
                                     // frame at one setting last)
  double threshold_fraction = 0.0;
  uint32_t threshold_count = 0;  // the threshold applied [pixels]
  ExposureLimits limits;         // the limits in force after this probe
  bool limits_updated = false;   // false: samples missing, previous limits kept
  bool fell_back_to_full_range = false;
  std::string status;  // one line for logs and diagnostics
  // Adaptive probes: the cycle's nE settings chosen for coverage (empty for
  // the paper's probe: spaced between the limits), and the valid pixels their
  // union covers in the probe frames.
  std::vector<double> cycle_settings;
  uint32_t covered_count = 0;
  // Adaptive: the settings between chosen ones the probe did not measure,
  // which the exploring slot takes set by set (CoverageChoice::explored; the
  // status names the slot).
  std::vector<double> explored;
  // Times the probe started again because frames were missing (the status says so).
  int restarts = 0;
};

// `count` settings evenly over the full range [0, 100], ascending (count >= 2).
std::vector<double> probeSettings(int count);

// The threshold is max(threshold_fraction x best N, min_valid_count).
ProbeResult evaluateProbe(const std::vector<ProbeSample>& samples, double threshold_fraction,
                          uint32_t min_valid_count, const ExposureLimits& previous);

}  // namespace hdr_stereo::exposure
