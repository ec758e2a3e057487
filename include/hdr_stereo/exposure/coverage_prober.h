#pragma once

// The coverage prober's decision (the `adaptive` limits mode; the paper's
// limit prober is limit_prober.h): from the valid masks of the probe frames,
// one at each probe setting over the full range, choose the nE cycle settings
// whose valid pixels together cover most of the image, by greedy set cover: each
// next setting is the probed one that adds the most pixels no chosen setting
// has yet. A setting that adds fewer than `min_gain` pixels is not worth a
// frame of the cycle for coverage; the remaining slots then go where they are
// most likely to help:
//   1. probed settings that see at least `min_gain` valid pixels (redundant
//      exposures raise the merged confidence and survive small changes),
//   2. midpoints of the widest gaps between chosen settings one probe spacing
//      apart (both ends useful, so the setting between them is too),
//   3. midpoints of the widest gaps within half a probe spacing around the
//      chosen settings.
// No probed setting reaching `min_gain` falls back to the full range, evenly.

#include <cstdint>
#include <string>
#include <vector>

#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo {
namespace exposure {

struct CoverageSample {
  double setting = 0.0;
  const stereo::ValidMask* mask = nullptr;  // valid pixels of the frame at `setting`
};

struct CoverageChoice {
  std::vector<double> settings;  // nE settings for the cycle, ascending
  std::vector<double> covering;  // the probed settings the set cover picked, in pick order
  uint32_t covered_count = 0;    // valid pixels in the union of the covering settings' masks
  bool fell_back_to_full_range = false;
  std::string status;  // one line for logs and diagnostics
};

// `samples` need masks of one size (std::invalid_argument otherwise) and
// n_settings >= 1; a sample without a mask is not considered.
CoverageChoice chooseCoverageSettings(const std::vector<CoverageSample>& samples, int n_settings,
                                      uint32_t min_gain);

}  // namespace exposure
}  // namespace hdr_stereo
