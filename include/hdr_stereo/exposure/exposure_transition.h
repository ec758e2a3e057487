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

#include <optional>
#include <string>

#include "hdr_stereo/camera/stereo_camera.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"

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
};

// From the frame's true_exposure (left) and true_exposure_right; no
// transition is seen where the backend reports neither.
FrameExposure checkFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space);

// The one rule camera_node and the experiments label a planned frame by: a
// frame mid-transition goes to scheduler->onFrameInTransition. Otherwise a
// frame at another exposure than its label's: where `exact` (the
// simulator, whose applied exposure is exact), to onExposureNotTaken
// (`not_taken`, may be null, is set); else (a read-back, rounded to the
// camera's steps) when more than kSameExposureRatio off, it is
// kNotAsLabelled, to onFrameInTransition.
FrameExposure labelByFrameExposure(const camera::StereoFrame& frame, const ExposureSpace& space,
                                   bool exact, ExposureScheduler* scheduler, FramePlan* plan,
                                   bool* not_taken = nullptr);

}  // namespace hdr_stereo::exposure
