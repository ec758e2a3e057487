#pragma once

// cfg/Stereo.cfg <-> the core's MatcherParams. The cfg is the one place where
// the matcher parameters, their ranges and defaults are declared.

#include <hdr_stereo/StereoConfig.h>
#include <ros/node_handle.h>

#include <string>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo_ros {

// Moves a reconfigure request onto what the matcher accepts (odd windows,
// disparity_range a multiple of 16, prefilter_cap within the 16-bit SAD bound,
// saturation above black); returns what was changed, empty if nothing.
std::string sanitizeStereoConfig(hdr_stereo::StereoConfig& config);

hdr_stereo::stereo::MatcherParams toMatcherParams(const hdr_stereo::StereoConfig& config,
                                                  int threads);

// The Stereo.cfg parameters as set on the private node handle at start, each
// checked against its declared range, then as a whole; throws ParameterError
// naming the parameter (dynamic_reconfigure would only clamp them silently).
hdr_stereo::StereoConfig startStereoConfig(const ros::NodeHandle& private_nh);

}  // namespace hdr_stereo_ros
