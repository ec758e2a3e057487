#include "hdr_stereo/exposure/coverage_prober.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo {
namespace exposure {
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

}  // namespace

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
  CoverageChoice choice;
  std::ostringstream status;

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
    choice.covered_count = covered.count();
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
  // 1. Redundant but useful probed settings, most valid pixels first.
  std::vector<std::pair<uint32_t, double>> useful;
  for (size_t i = 0; i < usable.size(); ++i) {
    const uint32_t count = usable[i].mask->count();
    if (!taken[i] && count >= floor) useful.push_back({count, usable[i].setting});
  }
  std::sort(useful.begin(), useful.end(), [](const auto& a, const auto& b) { return a > b; });
  for (const auto& [count, setting] : useful) {
    if (static_cast<int>(settings.size()) >= n_settings) break;
    settings.push_back(setting);
  }
  // Spacing of the probe grid (the closest two probed settings).
  double spacing = kMaxSetting - kMinSetting;
  for (size_t i = 1; i < usable.size(); ++i) {
    spacing = std::min(spacing, std::max(usable[i].setting - usable[i - 1].setting, kSameSetting));
  }
  // 2. Between useful neighbours; 3. around them.
  for (int pass = 0; pass < 2; ++pass) {
    // Pass 3's bounds: half a spacing beyond the settings chosen so far.
    const auto [lowest, highest] = std::minmax_element(settings.begin(), settings.end());
    const double below = std::max(kMinSetting, *lowest - 0.5 * spacing);
    const double above = std::min(kMaxSetting, *highest + 0.5 * spacing);
    while (static_cast<int>(settings.size()) < n_settings) {
      std::vector<double> points = settings;
      if (pass == 1) {
        points.push_back(below);
        points.push_back(above);
      }
      std::sort(points.begin(), points.end());
      double midpoint = 0.0;
      if (!widestGapMidpoint(points, pass == 0 ? spacing : kMaxSetting, &midpoint) ||
          contains(settings, midpoint)) {
        break;
      }
      settings.push_back(midpoint);
    }
  }
  // Fewer distinct settings than slots (a one-setting range): repeat the best.
  while (static_cast<int>(settings.size()) < n_settings) settings.push_back(choice.covering[0]);
  std::sort(settings.begin(), settings.end());
  choice.settings = settings;

  status << "settings";
  for (double s : choice.settings) status << " " << std::round(s * 10.0) / 10.0;
  status << " (set cover: " << choice.covering.size() << " probed settings cover "
         << choice.covered_count << " valid pixels)";
  choice.status = status.str();
  return choice;
}

}  // namespace exposure
}  // namespace hdr_stereo
