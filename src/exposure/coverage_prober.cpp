#include "hdr_stereo/exposure/coverage_prober.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {
namespace {

constexpr double kSameSetting = 1e-6;

bool contains(const std::vector<double>& settings, double s) {
  return std::any_of(settings.begin(), settings.end(),
                     [s](double t) { return std::abs(t - s) < kSameSetting; });
}

// The midpoint of the widest gap between neighbours of `points` (sorted) no
// wider than `max_gap`; false if there is none.
bool widestGapMidpoint(const std::vector<double>& points, double max_gap, double* midpoint) {
  double widest = 0.0;
  for (size_t i = 1; i < points.size(); ++i) {
    const double gap = points[i] - points[i - 1];
    if (gap > widest + kSameSetting && gap <= max_gap + kSameSetting) {
      widest = gap;
      *midpoint = 0.5 * (points[i] + points[i - 1]);
    }
  }
  return widest > 2 * kSameSetting;
}

// Spacing of the probe grid: the closest two distinct probed settings
// (`sorted` by setting; the full range when there is only one).
double probeSpacing(const std::vector<CoverageSample>& sorted) {
  double spacing = kMaxSetting - kMinSetting;
  for (size_t i = 1; i < sorted.size(); ++i) {
    const double gap = sorted[i].setting - sorted[i - 1].setting;
    if (gap >= kSameSetting) spacing = std::min(spacing, gap);
  }
  return spacing;
}

// The masks the choice weighs (`sorted` by setting): each pixel only at the
// settings within one probe spacing of the highest probed setting that
// matches it. A pixel's signal grows with exposure until it clips, so the
// highest setting that still matches it matches it best, and a setting far
// below sees it darker, with more of its matches the noise's (on the
// simulated drives the share of wrong disparities among valid ones rises from
// under 1% at mid settings to 5-17% at the lowest). Counted everywhere it is
// valid, such a pixel made low settings look as if they saw it, and the
// settings above, which see it well, look as if they added nothing. The
// setting one spacing below keeps its share: it is the next best frame of
// the pixel, and a probe frame's validity at the top is itself one draw.
std::vector<stereo::ValidMask> bestExposedMasks(const std::vector<CoverageSample>& sorted,
                                                double spacing) {
  std::vector<stereo::ValidMask> best(sorted.size());
  if (sorted.empty()) return best;
  stereo::ValidMask above = *sorted.back().mask;  // pixels matched further than a spacing up
  std::fill(above.bits.begin(), above.bits.end(), 0);
  size_t lowest_above = sorted.size();  // sorted[lowest_above..] are in `above`
  for (size_t i = sorted.size(); i-- > 0;) {
    while (lowest_above > 0 &&
           sorted[lowest_above - 1].setting > sorted[i].setting + spacing + kSameSetting) {
      stereo::unite(&above, *sorted[--lowest_above].mask);
    }
    best[i] = *sorted[i].mask;
    stereo::subtract(&best[i], above);
  }
  return best;
}

// Valid pixels of the first sample at each of `settings`, together.
uint32_t unionCount(const std::vector<CoverageSample>& samples,
                    const std::vector<double>& settings) {
  std::optional<stereo::ValidMask> all;
  for (double setting : settings) {
    for (const auto& sample : samples) {
      if (std::abs(sample.setting - setting) >= kSameSetting) continue;
      if (all) {
        stereo::unite(&*all, *sample.mask);
      } else {
        all = *sample.mask;
      }
      break;
    }
  }
  return all ? all->count() : 0;
}

// Settings the probe did not measure between chosen ones: the midpoint of
// each gap between neighbouring distinct `sorted` settings no wider than one probe
// spacing. A surface matched only between two probe settings is invisible to
// the choice; the map takes every frame, so the slot that adds least explores
// these (a midpoint sees, the response being monotone in exposure, what both
// ends see, so a set loses at most the weakest pick's own pixels).
std::vector<double> unmeasuredBetween(const std::vector<double>& sorted, double spacing) {
  std::vector<double> midpoints;
  for (size_t i = 1; i < sorted.size(); ++i) {
    const double gap = sorted[i] - sorted[i - 1];
    if (gap > kSameSetting && gap <= spacing + kSameSetting) {
      midpoints.push_back(0.5 * (sorted[i] + sorted[i - 1]));
    }
  }
  return midpoints;
}

// The weakest slot explores (above) when there is a second slot to keep.
// Called last, on the sorted settings: it adds to the status.
void exploreFrom(double weakest, double spacing, CoverageChoice* choice) {
  if (choice->settings.size() < 2) return;
  choice->exploring_setting = weakest;
  choice->explored = unmeasuredBetween(choice->settings, spacing);
  if (choice->explored.empty()) return;
  std::ostringstream status;
  status << "; the slot at " << std::round(weakest * 10.0) / 10.0 << " explores";
  for (double s : choice->explored) status << " " << std::round(s * 10.0) / 10.0;
  choice->status += status.str();
}

}  // namespace

namespace {

// Greedy on the expected number of pixels the merged set finds, each of the
// nE frames finding a pixel it can match with probability `redraw`:
// sum over pixels of 1 - (1 - redraw)^(frames that can match it). A frame
// at a setting adds, per pixel it matches, redraw x (1 - redraw)^(frames
// chosen so far that match it): a pixel no chosen frame matches counts
// `redraw` (the set cover's new pixel), one already matched counts less with
// every frame that matches it. A setting can be chosen more than once: on a
// noisy camera another frame where most of the scene is matched adds more
// than one at a setting that matches a few pixels more. With redraw 1 this
// is the set cover. Greedy on this coverage function (monotone, submodular)
// is within 1 - 1/e of the best choice of nE frames among the probed settings.
//
// Distinct settings come first, though: while a probed setting matches at
// least `floor` pixels no chosen frame matches, it takes the next slot (the
// one with the most such pixels, the set cover's pick). A merged set gains
// from a second draw of pixels already matched, the map does not: it takes
// every frame and draws each chosen setting again in every set the choice
// serves (25 sets in a 5 s probe period at 25 Hz), so a pixel matched at a
// rate well above 1/25 is all but surely mapped, and only a setting that sees
// it can add a surface. On a moving camera the measured rate is low (what
// moves between the pair's frames reads as noise), and weighing by it alone
// dropped such settings for repeats of the strongest (on the simulated drives).
// The slots left after the set cover go to the expected coverage.
// `usable`: the best-exposed masks the choice weighs; `raw`: the frames' own
// (what the chosen settings cover).
CoverageChoice chooseExpectedCoverage(const std::vector<CoverageSample>& usable,
                                      const std::vector<CoverageSample>& raw, int n_settings,
                                      uint32_t floor, double redraw, double spacing) {
  CoverageChoice choice;
  const stereo::ValidMask& first = *usable[0].mask;
  const size_t pixels = static_cast<size_t>(first.width) * static_cast<size_t>(first.height);
  std::vector<uint8_t> matched(pixels, 0);  // chosen frames that match each pixel
  std::vector<double> unfound(static_cast<size_t>(n_settings) + 1, 1.0);  // (1 - redraw)^k
  for (size_t k = 1; k < unfound.size(); ++k) unfound[k] = unfound[k - 1] * (1.0 - redraw);
  auto gainOf = [&](const stereo::ValidMask& mask) {
    double gain = 0.0;
    for (size_t byte = 0; byte < mask.bits.size(); ++byte) {
      for (unsigned bits = mask.bits[byte]; bits; bits &= bits - 1) {
        gain += unfound[matched[byte * 8 + static_cast<size_t>(__builtin_ctz(bits))]];
      }
    }
    return redraw * gain;
  };
  stereo::ValidMask covered = first;
  std::fill(covered.bits.begin(), covered.bits.end(), 0);
  auto candidate = [&](size_t i) {
    if (usable[i].mask->count() < floor) return false;  // too few pixels to judge a setting by
    // A setting's second frame (the re-draw rate's) is no other candidate.
    return i == 0 || std::abs(usable[i].setting - usable[i - 1].setting) >= kSameSetting;
  };
  double expected = 0.0;
  while (static_cast<int>(choice.settings.size()) < n_settings) {
    int best = -1;
    double best_gain = 0.0;
    for (size_t i = 0; i < usable.size(); ++i) {
      if (!candidate(i)) continue;
      const double gain = gainOf(*usable[i].mask);
      if (gain > best_gain) {
        best_gain = gain;
        best = static_cast<int>(i);
      }
    }
    // The set cover's pick while one adds `floor` pixels (above).
    int cover = -1;
    uint32_t cover_gain = 0;
    for (size_t i = 0; i < usable.size(); ++i) {
      if (!candidate(i)) continue;
      const uint32_t gain = stereo::countNew(covered, *usable[i].mask);
      if (gain > cover_gain) {
        cover_gain = gain;
        cover = static_cast<int>(i);
      }
    }
    if (cover >= 0 && cover_gain >= floor) {
      best = cover;
      best_gain = gainOf(*usable[cover].mask);
    }
    // Fewer than the floor's pixels expected: not worth a frame; the set
    // cover and its spare-slot rules (chooseCoverageSettings) choose instead.
    if (best < 0 || best_gain < floor) break;
    const stereo::ValidMask& mask = *usable[best].mask;
    for (size_t byte = 0; byte < mask.bits.size(); ++byte) {
      for (unsigned bits = mask.bits[byte]; bits; bits &= bits - 1) {
        ++matched[byte * 8 + static_cast<size_t>(__builtin_ctz(bits))];
      }
    }
    expected += best_gain;
    choice.settings.push_back(usable[best].setting);
    if (!contains(choice.covering, usable[best].setting)) {
      choice.covering.push_back(usable[best].setting);
      stereo::unite(&covered, mask);
    }
  }
  if (static_cast<int>(choice.settings.size()) < n_settings) return CoverageChoice{};
  const double weakest = choice.settings.back();  // the last pick
  std::sort(choice.settings.begin(), choice.settings.end());
  choice.covered_count = unionCount(raw, choice.covering);
  choice.redraw_rate = redraw;
  std::ostringstream status;
  status << "settings";
  for (double s : choice.settings) status << " " << std::round(s * 10.0) / 10.0;
  status << " (expected coverage at a re-draw rate of " << std::round(redraw * 1000.0) / 1000.0
         << ": " << std::lround(expected) << " pixels; " << choice.covering.size()
         << " probed settings cover " << choice.covered_count << " valid pixels)";
  choice.status = status.str();
  exploreFrom(weakest, spacing, &choice);
  return choice;
}

}  // namespace

std::optional<double> redrawRate(const std::vector<CoverageSample>& samples, uint32_t min_pixels) {
  // Two frames at one setting: the pixels both have over the mean of their
  // counts is the chance that another frame there finds a pixel one frame
  // found (its noise draws the rest).
  uint64_t both = 0, each = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    for (size_t j = i + 1; j < samples.size(); ++j) {
      if (std::abs(samples[i].setting - samples[j].setting) >= kSameSetting) continue;
      const uint32_t a = samples[i].mask->count(), b = samples[j].mask->count();
      both += b - stereo::countNew(*samples[i].mask, *samples[j].mask);
      each += a + b;
    }
  }
  if (each < 2ull * std::max<uint32_t>(min_pixels, 1)) return std::nullopt;
  return 2.0 * static_cast<double>(both) / static_cast<double>(each);
}

CoverageChoice chooseCoverageSettings(const std::vector<CoverageSample>& samples, int n_settings,
                                      uint32_t min_gain) {
  if (n_settings < 1) throw std::invalid_argument("coverage prober: n_settings must be >= 1");
  std::vector<CoverageSample> usable;
  for (const auto& sample : samples) {
    if (sample.mask && !sample.mask->empty()) usable.push_back(sample);
  }
  for (size_t i = 1; i < usable.size(); ++i)
    stereo::requireSameSize(*usable[0].mask, *usable[i].mask);
  std::sort(usable.begin(), usable.end(),
            [](const CoverageSample& a, const CoverageSample& b) { return a.setting < b.setting; });
  const uint32_t floor = std::max<uint32_t>(min_gain, 1);
  // From here on the choice weighs each pixel where it is best exposed; what
  // the chosen settings cover is counted on the frames' own masks (raw).
  const std::vector<CoverageSample> raw = usable;
  const double spacing = probeSpacing(usable);
  const std::vector<stereo::ValidMask> best_exposed = bestExposedMasks(usable, spacing);
  for (size_t i = 0; i < usable.size(); ++i) usable[i].mask = &best_exposed[i];
  CoverageChoice choice;
  std::ostringstream status;
  const std::optional<double> redraw = redrawRate(usable, floor);
  if (redraw && *redraw < 1.0 && *redraw > 0.0) {
    choice = chooseExpectedCoverage(usable, raw, n_settings, floor, *redraw, spacing);
    if (!choice.settings.empty()) return choice;
    choice = CoverageChoice{};
  }
  // The set cover and its rules take one frame per setting (a second one is
  // the re-draw rate's, and its own noise is no coverage).
  usable.erase(std::unique(usable.begin(), usable.end(),
                           [](const CoverageSample& a, const CoverageSample& b) {
                             return std::abs(a.setting - b.setting) < kSameSetting;
                           }),
               usable.end());

  // Greedy set cover over the probed settings.
  std::vector<bool> taken(usable.size(), false);
  if (!usable.empty()) {
    stereo::ValidMask covered = *usable[0].mask;
    std::fill(covered.bits.begin(), covered.bits.end(), 0);
    while (static_cast<int>(choice.covering.size()) < n_settings) {
      int best = -1;
      uint32_t best_gain = 0;
      for (size_t i = 0; i < usable.size(); ++i) {
        if (taken[i]) continue;
        const uint32_t gain = stereo::countNew(covered, *usable[i].mask);
        if (gain > best_gain) {
          best_gain = gain;
          best = static_cast<int>(i);
        }
      }
      if (best < 0 || best_gain < floor) break;
      taken[best] = true;
      stereo::unite(&covered, *usable[best].mask);
      choice.covering.push_back(usable[best].setting);
    }
    choice.covered_count = unionCount(raw, choice.covering);
  }
  if (choice.covering.empty()) {
    for (int i = 0; i < n_settings; ++i) {
      choice.settings.push_back(n_settings == 1 ? 0.5 * (kMinSetting + kMaxSetting)
                                                : kMinSetting + (kMaxSetting - kMinSetting) * i /
                                                                    (n_settings - 1));
    }
    choice.fell_back_to_full_range = true;
    status << "no probe setting had " << floor << " valid pixels; full range";
    choice.status = status.str();
    return choice;
  }

  std::vector<double> settings = choice.covering;
  // 1.+2. Spare slots, one at a time, to the candidate expected to see the
  // most: an unchosen probed setting sees its own valid pixels; a setting
  // between two neighbours no more than a probe spacing apart sees (the
  // response being monotone in exposure) at least the pixels both ends see,
  // worth the less the closer they are (two close frames are nearly one).
  // A weak probed setting is thereby not preferred to a frame between two
  // strong ones: on a noisy camera a frame's valid pixels are a random draw
  // of those it can match, and another draw where most are seen adds more.
  struct Known {
    double setting;
    const stereo::ValidMask* mask;  // a probed setting's, or the one both ends of a gap share
    std::shared_ptr<stereo::ValidMask> owned;
  };
  std::vector<Known> known;
  for (size_t i = 0; i < usable.size(); ++i) {
    if (taken[i]) known.push_back({usable[i].setting, usable[i].mask, nullptr});
  }
  auto seen = [](const stereo::ValidMask& a, const stereo::ValidMask& b) {
    return b.count() - stereo::countNew(a, b);  // pixels both masks have
  };
  while (static_cast<int>(settings.size()) < n_settings) {
    double best_value = 0.0, best_setting = 0.0, best_gap = 0.0;
    int best_probe = -1;
    const stereo::ValidMask* best_a = nullptr;
    const stereo::ValidMask* best_b = nullptr;
    for (size_t i = 0; i < usable.size(); ++i) {
      const double count = usable[i].mask->count();
      if (!taken[i] && count >= floor && count > best_value) {
        best_value = count;
        best_probe = static_cast<int>(i);
      }
    }
    std::sort(known.begin(), known.end(),
              [](const Known& a, const Known& b) { return a.setting < b.setting; });
    for (size_t i = 1; i < known.size(); ++i) {
      const double gap = known[i].setting - known[i - 1].setting;
      if (gap > spacing + kSameSetting || gap < 2 * kSameSetting) continue;
      const double value = seen(*known[i - 1].mask, *known[i].mask) * gap / spacing;
      // Ties go to the wider gap (the frame further from both ends).
      const bool better =
          value > best_value || (value == best_value && best_probe < 0 && gap > best_gap);
      if (value >= floor && better) {
        best_value = value;
        best_gap = gap;
        best_probe = -1;
        best_setting = 0.5 * (known[i].setting + known[i - 1].setting);
        best_a = known[i - 1].mask;
        best_b = known[i].mask;
      }
    }
    if (best_probe >= 0) {
      taken[best_probe] = true;
      settings.push_back(usable[best_probe].setting);
      known.push_back({usable[best_probe].setting, usable[best_probe].mask, nullptr});
    } else if (best_a) {
      auto both = std::make_shared<stereo::ValidMask>(*best_a);
      stereo::intersect(both.get(), *best_b);
      settings.push_back(best_setting);
      known.push_back({best_setting, both.get(), both});
    } else {
      break;
    }
  }
  // 3. Around them: midpoints of the widest gaps within half a probe spacing
  // beyond the settings chosen so far.
  {
    const auto [lowest, highest] = std::minmax_element(settings.begin(), settings.end());
    const double below = std::max(kMinSetting, *lowest - 0.5 * spacing);
    const double above = std::min(kMaxSetting, *highest + 0.5 * spacing);
    while (static_cast<int>(settings.size()) < n_settings) {
      std::vector<double> points = settings;
      points.push_back(below);
      points.push_back(above);
      std::sort(points.begin(), points.end());
      double midpoint = 0.0;
      if (!widestGapMidpoint(points, kMaxSetting, &midpoint) || contains(settings, midpoint)) {
        break;
      }
      settings.push_back(midpoint);
    }
  }
  // Fewer distinct settings than slots (a one-setting range): repeat the best.
  while (static_cast<int>(settings.size()) < n_settings) settings.push_back(choice.covering[0]);
  const double weakest = settings.back();  // the last slot filled
  std::sort(settings.begin(), settings.end());
  choice.settings = settings;

  status << "settings";
  for (double s : choice.settings) status << " " << std::round(s * 10.0) / 10.0;
  status << " (set cover: " << choice.covering.size() << " probed settings cover "
         << choice.covered_count << " valid pixels)";
  choice.status = status.str();
  exploreFrom(weakest, spacing, &choice);
  return choice;
}

}  // namespace hdr_stereo::exposure
