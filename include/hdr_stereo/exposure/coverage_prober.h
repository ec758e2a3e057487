#pragma once

// The coverage prober's decision (the `adaptive` limits mode; the paper's
// limit prober is limit_prober.h): from the valid masks of the probe frames,
// one at each probe setting over the full range, choose the nE cycle settings
// whose valid pixels together cover most of the image, by greedy set cover: each
// next setting is the probed one that adds the most pixels no chosen setting
// has yet. A setting that adds fewer than `min_gain` pixels is not worth a
// frame of the cycle for coverage; the remaining slots then go, one at a
// time, to the candidate expected to see the most valid pixels:
//   1. an unchosen probed setting: its own valid pixels;
//   2. the midpoint between two neighbouring chosen settings no more than a
//      probe spacing apart: the pixels both ends see (the response is monotone
//      in exposure, so the setting between sees them too), times its gap over
//      the probe spacing (close frames are nearly one frame);
//   ties to the wider gap; then 3. midpoints of the widest gaps within half a
//   probe spacing around the chosen settings.
// On a noisy camera a frame's valid pixels are a random draw of those it can
// match, so another frame where most are seen adds more to the merged set
// than one at a setting that sees little (realistic camera).
// No probed setting reaching `min_gain` falls back to the full range, evenly.
//
// Every rule weighs a pixel only at the settings within one probe spacing of
// the highest probed setting that matches it (where it is best exposed: its
// signal grows with exposure until it clips, and far below that more of its
// matches are the noise's); covered_count counts the frames' own masks.
//
// With a re-draw rate below 1 (measured on the probe, which takes a second
// frame at one setting: redrawRate), the choice is instead: the set cover's
// picks while one adds `min_gain` pixels no chosen setting has (a surface only
// a setting that sees it can add to the map, which takes every frame), then
// greedy on the expected number of pixels the nE frames find, a pixel being
// found by each frame that can match it with the re-draw rate's chance; a
// setting may be chosen more than once. Where that cannot fill the nE slots
// with expected gains of `min_gain` each, the set cover and the rules above
// choose.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::exposure {

struct CoverageSample {
  double setting = 0.0;
  const stereo::ValidMask* mask = nullptr;  // valid pixels of the frame at `setting`
};

struct CoverageChoice {
  std::vector<double> settings;  // nE settings for the cycle, ascending
  // The probed settings picked, in pick order: the first is the one that matched most.
  std::vector<double> covering;
  uint32_t covered_count = 0;  // valid pixels in the union of the covering settings' masks
  bool fell_back_to_full_range = false;
  // The chance that a frame finds a pixel it can match (redrawRate); 1: the
  // set cover and the spare-slot rules chose.
  double redraw_rate = 1.0;
  // The slot whose frame adds least (the choice's last pick, one of
  // `settings`) and the settings it takes in turn, set by set, after its own:
  // midpoints between neighbouring chosen settings one probe spacing apart,
  // which the probe did not measure. Empty: every set at `settings`.
  double exploring_setting = 0.0;
  std::vector<double> explored;
  std::string status;  // one line for logs and diagnostics
};

// From probe samples with two (or more) frames at one setting: the share
// of the pixels one frame has that the other has too, the chance that a frame
// finds a pixel it can match (its noise draws the rest). Empty without such a
// pair, or when its frames have fewer than `min_pixels` valid pixels.
std::optional<double> redrawRate(const std::vector<CoverageSample>& samples, uint32_t min_pixels);

// `samples` need masks of one size (std::invalid_argument otherwise) and
// n_settings >= 1; a sample without a mask is not considered.
CoverageChoice chooseCoverageSettings(const std::vector<CoverageSample>& samples, int n_settings,
                                      uint32_t min_gain);

}  // namespace hdr_stereo::exposure
