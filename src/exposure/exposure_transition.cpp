#include "hdr_stereo/exposure/exposure_transition.h"

#include <cmath>

namespace hdr_stereo::exposure {

namespace {

bool sameRatio(double a, double b) {
  return std::abs(a - b) <= kSameExposureRatio * std::max(a, b);
}

// The space uses the shutter up to its maximum before any gain: a frame with
// both a shorter shutter and more gain than that has one feature of one
// command and the other of another.
bool onTheCurve(const camera::Exposure& exposure, const ExposureSpace& space) {
  const double gain_step_db = 20.0 * std::log10(1.0 + kSameExposureRatio);
  return exposure.shutter_s >= space.shutterMax() * (1.0 - kSameExposureRatio) ||
         exposure.gain_db <= space.range().gain_min_db + gain_step_db;
}

}  // namespace

const char* transitionName(ExposureTransition transition) {
  switch (transition) {
    case ExposureTransition::kEyesApart:
      return "eyes_apart";
    case ExposureTransition::kShutterGainApart:
      return "shutter_gain_apart";
    case ExposureTransition::kNotAsLabelled:
      return "not_as_labelled";
    case ExposureTransition::kNone:
      break;
  }
  return "none";
}

FrameExposure checkFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space) {
  FrameExposure result;
  if (frame.true_exposure) result.left_setting = space.toSetting(*frame.true_exposure);
  if (frame.true_exposure_right) result.right_setting = space.toSetting(*frame.true_exposure_right);
  if (frame.true_exposure && frame.true_exposure_right && frame.left_exposure_reported &&
      frame.right_exposure_reported) {
    const camera::Exposure& l = *frame.true_exposure;
    const camera::Exposure& r = *frame.true_exposure_right;
    if (!sameRatio(l.shutter_s, r.shutter_s) ||
        !sameRatio(camera::linearExposure(l), camera::linearExposure(r))) {
      result.transition = ExposureTransition::kEyesApart;
      return result;
    }
  }
  for (const auto* eye : {&frame.true_exposure, &frame.true_exposure_right}) {
    if (*eye && !onTheCurve(**eye, space)) {
      result.transition = ExposureTransition::kShutterGainApart;
      return result;
    }
  }
  return result;
}

FrameExposure labelByFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space,
                                   bool exact, ExposureScheduler* scheduler, FramePlan* plan,
                                   bool* not_taken, EyeLevelCheck* levels) {
  if (not_taken) *not_taken = false;
  FrameExposure shown = checkFrameExposure(frame, space);
  if (levels && !(frame.left_exposure_reported && frame.right_exposure_reported)) {
    shown.by_levels = true;
    const bool apart =
        levels->eyesApart(frame.left, frame.right, plan->frame.effective_setting, space);
    // Eyes apart first, as by the read-back (a shutter and gain apart seen
    // on an inferred exposure does not say the eyes were together).
    if (apart) {
      const auto at = shown.left_setting ? shown.left_setting : plan->frame.effective_setting;
      shown.transition = ExposureTransition::kEyesApart;
      if (at) scheduler->onFrameInTransition(frame.stamp_s, *at, plan);
      return shown;
    }
  }
  if (!shown.left_setting) return shown;
  if (shown.transition != ExposureTransition::kNone) {
    scheduler->onFrameInTransition(frame.stamp_s, *shown.left_setting, plan);
    return shown;
  }
  if (!plan->frame.effective_setting) return shown;
  if (exact) {
    // Settings 1e-3 apart are one (the scale's resolution in ExposureInfo).
    constexpr double kSameSetting = 1e-3;
    if (std::abs(*shown.left_setting - *plan->frame.effective_setting) > kSameSetting) {
      scheduler->onExposureNotTaken(frame.stamp_s, *shown.left_setting, plan);
      if (not_taken) *not_taken = true;
    }
    return shown;
  }
  const camera::Exposure labelled = space.toExposure(*plan->frame.effective_setting);
  const camera::Exposure& left = *frame.true_exposure;
  if (!sameRatio(left.shutter_s, labelled.shutter_s) ||
      !sameRatio(camera::linearExposure(left), camera::linearExposure(labelled))) {
    shown.transition = ExposureTransition::kNotAsLabelled;
    scheduler->onFrameInTransition(frame.stamp_s, *shown.left_setting, plan);
  }
  return shown;
}

}  // namespace hdr_stereo::exposure
