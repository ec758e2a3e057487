#include "exposure_messages.h"

#include <algorithm>

namespace hdr_stereo_ros {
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

uint8_t mergeOf(const hdr_stereo::stereo::MergeTag& tag) {
  using hdr_stereo::ExposureInfo;
  switch (tag.kind) {
    case hdr_stereo::stereo::MergeTag::Kind::kSet:
      return ExposureInfo::MERGE_SET;
    case hdr_stereo::stereo::MergeTag::Kind::kGroup:
      return ExposureInfo::MERGE_GROUP;
    case hdr_stereo::stereo::MergeTag::Kind::kNone:
      return ExposureInfo::MERGE_NONE;
    case hdr_stereo::stereo::MergeTag::Kind::kLost:
      return ExposureInfo::MERGE_LOST;
  }
  return ExposureInfo::MERGE_GROUP;
}

}  // namespace

uint8_t toTransition(hdr_stereo::exposure::ExposureTransition transition) {
  using hdr_stereo::ExposureInfo;
  switch (transition) {
    case hdr_stereo::exposure::ExposureTransition::kEyesApart:
      return ExposureInfo::TRANSITION_EYES_APART;
    case hdr_stereo::exposure::ExposureTransition::kShutterGainApart:
      return ExposureInfo::TRANSITION_SHUTTER_GAIN_APART;
    case hdr_stereo::exposure::ExposureTransition::kNotAsLabelled:
      return ExposureInfo::TRANSITION_NOT_AS_LABELLED;
    case hdr_stereo::exposure::ExposureTransition::kNone:
      break;
  }
  return ExposureInfo::TRANSITION_NONE;
}

uint8_t toLimitsMode(hdr_stereo::exposure::LimitsMode mode) {
  using hdr_stereo::ExposureInfo;
  switch (mode) {
    case hdr_stereo::exposure::LimitsMode::kPaper:
      return ExposureInfo::LIMITS_PAPER;
    case hdr_stereo::exposure::LimitsMode::kAdaptive:
      return ExposureInfo::LIMITS_ADAPTIVE;
    case hdr_stereo::exposure::LimitsMode::kFull:
      return ExposureInfo::LIMITS_FULL;
  }
  return ExposureInfo::LIMITS_PAPER;
}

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
  info.merge = mergeOf(label.merge);
  info.set_index = static_cast<uint32_t>(std::max(label.merge.index, 0));
  info.set_size = static_cast<uint32_t>(std::max(label.merge.size, 0));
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
  limits.cycle_settings = result.cycle_settings;
  limits.covered_count = result.covered_count;
  return limits;
}

}  // namespace hdr_stereo_ros
