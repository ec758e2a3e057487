#include "hdr_stereo/exposure/limit_prober.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::exposure {
namespace {

// The setting between an accepted probe point `in` and its rejected outer
// neighbour `out` where N, linear between them, equals the threshold.
double crossing(const ProbeSample& in, const ProbeSample& out, double threshold) {
  const double n_in = *in.valid_count;
  const double n_out = *out.valid_count;
  if (n_in <= n_out) return in.setting;
  const double t = std::clamp((n_in - threshold) / (n_in - n_out), 0.0, 1.0);
  return in.setting + t * (out.setting - in.setting);
}

}  // namespace

std::vector<double> probeSettings(int count) {
  if (count < 2) throw std::invalid_argument("probe settings: count must be at least 2");
  std::vector<double> settings;
  for (int i = 0; i < count; ++i) {
    settings.push_back(kMinSetting + (kMaxSetting - kMinSetting) * i / (count - 1));
  }
  return settings;
}

ProbeResult evaluateProbe(const std::vector<ProbeSample>& samples, double threshold_fraction,
                          uint32_t min_valid_count, const ExposureLimits& previous) {
  ProbeResult result;
  result.samples = samples;
  std::sort(result.samples.begin(), result.samples.end(),
            [](const ProbeSample& a, const ProbeSample& b) { return a.setting < b.setting; });
  result.threshold_fraction = threshold_fraction;
  result.limits = previous;

  std::ostringstream status;
  std::vector<double> missing;
  uint32_t best = 0;
  for (const auto& sample : result.samples) {
    if (!sample.valid_count) {
      missing.push_back(sample.setting);
    } else {
      best = std::max(best, *sample.valid_count);
    }
  }
  if (result.samples.empty() || !missing.empty()) {
    status << "N missing or late at " << missing.size() << " of " << result.samples.size()
           << " probe settings (";
    for (size_t i = 0; i < missing.size(); ++i) status << (i ? ", " : "") << missing[i];
    status << "); kept limits [" << previous.min << ", " << previous.max << "]";
    result.status = status.str();
    return result;
  }

  const double threshold =
      std::max(threshold_fraction * best, static_cast<double>(min_valid_count));
  result.threshold_count = static_cast<uint32_t>(std::ceil(threshold));
  result.limits_updated = true;
  auto reaches = [&](const ProbeSample& s) { return *s.valid_count >= threshold && best > 0; };
  const auto first = std::find_if(result.samples.begin(), result.samples.end(), reaches);
  if (first == result.samples.end()) {
    result.fell_back_to_full_range = true;
    result.limits = ExposureLimits{};
    status << "no probe setting reached the threshold " << result.threshold_count << " (best N "
           << best << "); full range";
    result.status = status.str();
    return result;
  }
  const auto last = std::find_if(result.samples.rbegin(), result.samples.rend(), reaches);
  const size_t lo = first - result.samples.begin();
  const size_t hi = result.samples.size() - 1 - (last - result.samples.rbegin());
  result.limits.min =
      lo == 0 ? kMinSetting : crossing(result.samples[lo], result.samples[lo - 1], threshold);
  result.limits.max = hi + 1 == result.samples.size()
                          ? kMaxSetting
                          : crossing(result.samples[hi], result.samples[hi + 1], threshold);
  status << "limits [" << result.limits.min << ", " << result.limits.max << "] (best N " << best
         << ", threshold " << result.threshold_count << ")";
  result.status = status.str();
  return result;
}

}  // namespace hdr_stereo::exposure
