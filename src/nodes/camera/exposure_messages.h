#pragma once

// The exposure core's per-frame labels and probe results as hdr_stereo
// messages (ExposureInfo, ExposureLimits).

#include <hdr_stereo/ExposureInfo.h>
#include <hdr_stereo/ExposureLimits.h>

#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/exposure_transition.h"

namespace hdr_stereo_ros {

// `effective_setting`: the setting the frame was really exposed at (the
// simulator's truth, or the command a response delay old on hardware).
hdr_stereo::ExposureInfo toExposureInfo(const hdr_stereo::exposure::FrameLabel& label,
                                        double effective_setting,
                                        const hdr_stereo::exposure::ExposureSpace& space);

// ExposureInfo TRANSITION_* of a transition.
uint8_t toTransition(hdr_stereo::exposure::ExposureTransition transition);

// ExposureInfo LIMITS_* of a limits mode.
uint8_t toLimitsMode(hdr_stereo::exposure::LimitsMode mode);

hdr_stereo::ExposureLimits toExposureLimits(const hdr_stereo::exposure::ProbeResult& result);

}  // namespace hdr_stereo_ros
