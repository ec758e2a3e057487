#include "hdr_stereo/exposure/grey_world_controller.h"

#include <algorithm>
#include <cmath>

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {
namespace {
// A fraction of the full correction per step: saturated and black pixels make
// the mean a biased estimate of the exposure error.
constexpr double kDamping = 0.7;
constexpr double kMaxStep = 25.0;              // settings per update
constexpr double kDarkestMean = 1.0 / 1024.0;  // below the 10-bit ADC's first step
}  // namespace

GreyWorldController::GreyWorldController(double target, double span_db)
    : target_(target),
      setting_per_ln_(span_db > 0.0 ? kMaxSetting / (span_db * std::log(10.0) / 20.0) : 0.0) {}

double GreyWorldController::next(double setting, double mean_level) const {
  const double mean = std::max(std::isfinite(mean_level) ? mean_level : 0.0, kDarkestMean);
  const double step =
      std::clamp(kDamping * setting_per_ln_ * std::log(target_ / mean), -kMaxStep, kMaxStep);
  return std::clamp(setting + step, kMinSetting, kMaxSetting);
}

}  // namespace hdr_stereo::exposure
