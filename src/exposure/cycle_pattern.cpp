#include "hdr_stereo/exposure/cycle_pattern.h"

#include <cmath>
#include <stdexcept>

namespace hdr_stereo::exposure {

std::optional<CyclePatternType> parseCyclePattern(const std::string& name) {
  return common::findEnum(kCyclePatternNames, name);
}

std::string cyclePatternName(CyclePatternType type) {
  return common::enumName(kCyclePatternNames, type);
}

CyclePattern::CyclePattern(CyclePatternType type, int n_exposures)
    : type_(type), n_exposures_(n_exposures) {
  if (n_exposures < 1) {
    throw std::invalid_argument("cycle pattern: n_exposures = " + std::to_string(n_exposures) +
                                " must be at least 1");
  }
}

int CyclePattern::period() const {
  return type_ == CyclePatternType::kSawTooth ? n_exposures_ : 2 * n_exposures_;
}

int CyclePattern::index(uint64_t step) const {
  const int phase = static_cast<int>(step % static_cast<uint64_t>(period()));
  if (phase < n_exposures_) return phase;
  return period() - 1 - phase;  // the way down, each limit held for two frames
}

double CyclePattern::setting(int index, const ExposureLimits& limits) const {
  if (n_exposures_ == 1) return 0.5 * (limits.min + limits.max);
  const double t = static_cast<double>(index) / (n_exposures_ - 1);
  const double fraction = type_ == CyclePatternType::kSine ? 0.5 * (1.0 - std::cos(M_PI * t)) : t;
  return limits.min + fraction * (limits.max - limits.min);
}

std::vector<double> CyclePattern::settings(const ExposureLimits& limits) const {
  std::vector<double> values;
  for (int i = 0; i < n_exposures_; ++i) values.push_back(setting(i, limits));
  return values;
}

}  // namespace hdr_stereo::exposure
