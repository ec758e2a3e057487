#pragma once

// Narrow-run filter: drops the matches of a row's run of valid disparities
// that is narrower than the correlation window. Such a run's windows reach
// past both of its ends into pixels that found no match of their own (a
// clipped or textureless surface, an occlusion); what they matched is mostly
// the texture beyond, an edge's disparity rather than the pixel's (the
// fattening of a window matcher at depth edges). Measured on the simulated
// drives, these matches are a few percent of the valid ones but half of what
// the map gets wrong; the width comes from the window, not from a scene.

#include <opencv2/core.hpp>

#include <cstdint>

namespace hdr_stereo::stereo {

// disparity: CV_16SC1, changed in place; pixels equal to `invalid` are no
// match. Every maximal horizontal run of valid pixels shorter than min_width
// is set invalid (min_width <= 1 changes nothing).
void dropNarrowRuns(cv::Mat& disparity, int16_t invalid, int min_width);

}  // namespace hdr_stereo::stereo
