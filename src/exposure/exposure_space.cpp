#include "hdr_stereo/exposure/exposure_space.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::exposure {
namespace {

// Gain in dB is 20 log10 of the amplitude ratio; in natural log units:
constexpr double kLnPerDb = 0.11512925464970229;  // ln(10) / 20

void require(bool ok, const char* field, double value, const std::string& what) {
  if (!ok) {
    std::ostringstream message;
    message << "exposure range: " << field << " = " << value << " " << what;
    throw std::invalid_argument(message.str());
  }
}

uint32_t linearRaw(double value, double lo, double hi, uint32_t raw_lo, uint32_t raw_hi) {
  if (raw_hi <= raw_lo || hi <= lo) return raw_lo;
  const double fraction = std::clamp((value - lo) / (hi - lo), 0.0, 1.0);
  return static_cast<uint32_t>(std::lround(raw_lo + fraction * (raw_hi - raw_lo)));
}

double linearValue(uint32_t raw, double lo, double hi, uint32_t raw_lo, uint32_t raw_hi) {
  if (raw_hi <= raw_lo) return lo;
  const double fraction =
      std::clamp((static_cast<double>(raw) - raw_lo) / (raw_hi - raw_lo), 0.0, 1.0);
  return lo + fraction * (hi - lo);
}

}  // namespace

ExposureSpace::ExposureSpace(const camera::ExposureRange& range, double frame_period_s)
    : range_(range) {
  require(std::isfinite(frame_period_s) && frame_period_s > 0.0, "frame period", frame_period_s,
          "must be positive [s]");
  require(std::isfinite(range.shutter_min_s) && range.shutter_min_s > 0.0, "shutter_min_s",
          range.shutter_min_s, "must be positive [s]");
  require(std::isfinite(range.shutter_max_s) && range.shutter_max_s >= range.shutter_min_s,
          "shutter_max_s", range.shutter_max_s, "must be at least shutter_min_s [s]");
  require(range.shutter_min_s <= frame_period_s, "shutter_min_s", range.shutter_min_s,
          "must not exceed the frame period [s]");
  require(std::isfinite(range.gain_min_db), "gain_min_db", range.gain_min_db, "must be finite");
  require(std::isfinite(range.gain_max_db) && range.gain_max_db >= range.gain_min_db, "gain_max_db",
          range.gain_max_db, "must be at least gain_min_db [dB]");
  shutter_max_s_ = std::min(range.shutter_max_s, frame_period_s);
  log_min_ = std::log(range.shutter_min_s) + kLnPerDb * range.gain_min_db;
  log_max_ = std::log(shutter_max_s_) + kLnPerDb * range.gain_max_db;
}

double ExposureSpace::logExposure(const camera::Exposure& exposure) const {
  const double shutter = std::clamp(exposure.shutter_s, range_.shutter_min_s, shutter_max_s_);
  const double gain = std::clamp(exposure.gain_db, range_.gain_min_db, range_.gain_max_db);
  return std::log(shutter) + kLnPerDb * gain;
}

double ExposureSpace::spanDb() const {
  return (log_max_ - log_min_) / kLnPerDb;
}

camera::Exposure ExposureSpace::toExposure(double setting) const {
  const double fraction =
      std::isfinite(setting) ? std::clamp(setting, kMinSetting, kMaxSetting) / kMaxSetting : 0.0;
  const double log_exposure = log_min_ + fraction * (log_max_ - log_min_);
  camera::Exposure exposure;
  // Shutter first (at minimum gain), then gain with the shutter at its maximum.
  exposure.shutter_s = std::clamp(std::exp(log_exposure - kLnPerDb * range_.gain_min_db),
                                  range_.shutter_min_s, shutter_max_s_);
  exposure.gain_db = std::clamp((log_exposure - std::log(exposure.shutter_s)) / kLnPerDb,
                                range_.gain_min_db, range_.gain_max_db);
  return exposure;
}

double ExposureSpace::toSetting(const camera::Exposure& exposure) const {
  if (log_max_ <= log_min_) return kMinSetting;
  const double fraction = (logExposure(exposure) - log_min_) / (log_max_ - log_min_);
  return std::clamp(fraction * kMaxSetting, kMinSetting, kMaxSetting);
}

RawExposure ExposureSpace::toRaw(const camera::Exposure& exposure) const {
  RawExposure raw;
  raw.shutter = linearRaw(exposure.shutter_s, range_.shutter_min_s, range_.shutter_max_s,
                          range_.shutter_raw_min, range_.shutter_raw_max);
  raw.gain = linearRaw(exposure.gain_db, range_.gain_min_db, range_.gain_max_db,
                       range_.gain_raw_min, range_.gain_raw_max);
  return raw;
}

camera::Exposure ExposureSpace::fromRaw(const RawExposure& raw) const {
  camera::Exposure exposure;
  exposure.shutter_s = linearValue(raw.shutter, range_.shutter_min_s, range_.shutter_max_s,
                                   range_.shutter_raw_min, range_.shutter_raw_max);
  exposure.gain_db = linearValue(raw.gain, range_.gain_min_db, range_.gain_max_db,
                                 range_.gain_raw_min, range_.gain_raw_max);
  return exposure;
}

}  // namespace hdr_stereo::exposure
