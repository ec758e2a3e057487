#pragma once

// The exposure space: one setting E in [0, 100] for the pair (shutter, gain).
// E is linear in log exposure (log of shutter time x linear gain); the shutter
// is used first, up to its maximum but never beyond the frame period, then the
// gain. So equal steps in E are equal exposure ratios, which is what spreading
// the cycle's settings evenly between the limits needs.

#include <cstdint>

#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo::exposure {

constexpr double kMinSetting = 0.0;
constexpr double kMaxSetting = 100.0;

// IIDC register values of SHUTTER and GAIN.
struct RawExposure {
  uint32_t shutter = 0;
  uint32_t gain = 0;
};

class ExposureSpace {
 public:
  // `range` as the camera reports it (or as configured); `frame_period_s` caps
  // the shutter. Throws std::invalid_argument naming the inconsistent field.
  ExposureSpace(const camera::ExposureRange& range, double frame_period_s);

  // Setting E (clamped to [0, 100]) -> absolute shutter [s] and gain [dB].
  camera::Exposure toExposure(double setting) const;
  // Absolute exposure -> setting, clamped to [0, 100].
  double toSetting(const camera::Exposure& exposure) const;

  // Absolute <-> raw register values, linear between the reported boundaries
  // (IIDC cameras with absolute control map registers linearly; shutter in
  // time, gain in dB). A device reporting one raw value maps everything to it.
  RawExposure toRaw(const camera::Exposure& exposure) const;
  camera::Exposure fromRaw(const RawExposure& raw) const;

  // Usable shutter range: [shutter_min_s, min(shutter_max_s, frame period)].
  double shutterMax() const { return shutter_max_s_; }
  const camera::ExposureRange& range() const { return range_; }
  // Exposure ratio between E = 100 and E = 0 [dB, 20 log10].
  double spanDb() const;

 private:
  double logExposure(const camera::Exposure& exposure) const;

  camera::ExposureRange range_;
  double shutter_max_s_;
  double log_min_;  // natural log of (shutter x linear gain) at E = 0
  double log_max_;  // ... at E = 100
};

}  // namespace hdr_stereo::exposure
