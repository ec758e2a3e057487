#include "exposure_messages.h"

namespace hdr_stereo_camera {
namespace {

uint8_t modeOf(hdr_stereo::exposure::FrameRole role) {
  using hdr_stereo::ExposureInfo;
  using hdr_stereo::exposure::FrameRole;
  switch (role) {
    case FrameRole::kCycle:
      return ExposureInfo::MODE_BRACKET;
    case FrameRole::kProbe:
      return ExposureInfo::MODE_PROBE;
    case FrameRole::kAuto:
      return ExposureInfo::MODE_AUTO;
    case FrameRole::kFixed:
      return ExposureInfo::MODE_FIXED;
    case FrameRole::kSweep:
      return ExposureInfo::MODE_SWEEP;
  }
  return ExposureInfo::MODE_BRACKET;
}

}  // namespace

hdr_stereo::ExposureInfo toExposureInfo(const hdr_stereo::exposure::FrameLabel& label,
                                        double effective_setting,
                                        const hdr_stereo::exposure::ExposureSpace& space) {
  hdr_stereo::ExposureInfo info;
  info.mode = modeOf(label.role);
  info.commanded_setting = label.commanded_setting.value_or(effective_setting);
  info.effective_setting = effective_setting;
  info.settled = label.settled;
  const auto exposure = space.toExposure(effective_setting);
  const auto raw = space.toRaw(exposure);
  info.shutter_s = exposure.shutter_s;
  info.shutter_raw = raw.shutter;
  info.gain_db = exposure.gain_db;
  info.gain_raw = raw.gain;
  info.cycle_index = static_cast<uint32_t>(label.cycle_index);
  info.n_exposures = static_cast<uint32_t>(label.n_exposures);
  info.limit_min = label.limits.min;
  info.limit_max = label.limits.max;
  return info;
}

hdr_stereo::ExposureLimits toExposureLimits(const hdr_stereo::exposure::ProbeResult& result) {
  hdr_stereo::ExposureLimits limits;
  for (const auto& sample : result.samples) {
    limits.probe_settings.push_back(sample.setting);
    limits.valid_counts.push_back(sample.valid_count.value_or(0));
    limits.sample_received.push_back(sample.valid_count.has_value());
  }
  limits.threshold_fraction = result.threshold_fraction;
  limits.threshold_count = result.threshold_count;
  limits.limit_min = result.limits.min;
  limits.limit_max = result.limits.max;
  limits.limits_updated = result.limits_updated;
  limits.fell_back_to_full_range = result.fell_back_to_full_range;
  limits.status = result.status;
  return limits;
}

}  // namespace hdr_stereo_camera
