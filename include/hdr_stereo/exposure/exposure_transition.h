#pragma once

// Whether a frame was taken in the middle of an exposure transition, told
// from what the backend reports of each eye's applied exposure (the dc1394
// backend from both cameras' read-back and embedded frame info, the
// simulator from its own state): the eyes at different exposures (free
// running eyes out of phase take a command on different frames), or an eye
// whose shutter and gain come from different commands (the features take
// effect on different frames). Such a frame is exposed at no setting its
// label can name: it is merged with nothing and samples no probe; its eyes
// apart, it is not matched either (doc/exposure.md, "Exposure transitions").
// Where the backend cannot report an eye's exposure (StereoFrame's
// *_exposure_reported), the eyes' levels tell them apart instead
// (eye_level_check.h), with the same tag and consequences.

#include <optional>
#include <string>

#include "hdr_stereo/camera/stereo_camera.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/eye_level_check.h"

namespace hdr_stereo::exposure {

enum class ExposureTransition {
  kNone,              // both eyes at one point of the exposure space (or only one eye known)
  kEyesApart,         // the eyes' exposures differ
  kShutterGainApart,  // an eye's shutter short of its maximum with gain above its minimum
  // Both eyes at one exposure, not the label's (a camera whose features'
  // delays differ from the one the labels count with); told only where the
  // exposure is a read-back (not exact), by kSameExposureRatio.
  kNotAsLabelled,
};

// "none", "eyes_apart", "shutter_gain_apart", "not_as_labelled": the names
// in disparity_stats and diagnostics.
const char* transitionName(ExposureTransition transition);

// Exposures closer than this ratio are one (1 %: finer than two settings of
// any bracket, nE = 5 over 20 dB or more being 15 % apart or more; coarser
// than a camera's read-back rounding from 1 ms up).
constexpr double kSameExposureRatio = 0.01;

struct FrameExposure {
  ExposureTransition transition = ExposureTransition::kNone;
  std::optional<double> left_setting;   // the left eye's applied exposure as a setting
  std::optional<double> right_setting;  // the right eye's, where the backend reports it
  // The eyes were compared by their levels (an eye's exposure not reported),
  // not by their read-back.
  bool by_levels = false;
};

// From the frame's true_exposure (left) and true_exposure_right; the eyes
// are compared only where both are reported (an inferred exposure is no
// evidence of where an eye really was); no transition is seen where the
// backend reports neither.
FrameExposure checkFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space);

// The one rule camera_node and the experiments label a planned frame by: a
// frame mid-transition goes to scheduler->onFrameInTransition. Otherwise a
// frame at another exposure than its label's: where `exact` (the
// simulator, whose applied exposure is exact), to onExposureNotTaken
// (`not_taken`, may be null, is set); else (a read-back, rounded to the
// camera's steps) when more than kSameExposureRatio off, it is
// kNotAsLabelled, to onFrameInTransition. Where an eye's exposure is not
// reported and `levels` is given, `levels` decides whether the eyes are
// apart (kEyesApart, to onFrameInTransition at the left eye's setting where
// known, else the label's).
FrameExposure labelByFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space,
                                   bool exact, ExposureScheduler* scheduler, FramePlan* plan,
                                   bool* not_taken = nullptr, EyeLevelCheck* levels = nullptr);

}  // namespace hdr_stereo::exposure
