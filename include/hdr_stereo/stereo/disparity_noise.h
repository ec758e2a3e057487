#pragma once

// The disparity noise of one frame, measured on the frame alone (no ground
// truth): a plane's disparity is an affine function of the pixel coordinates,
// so along a row (and a column) the second difference of three disparities one
// correlation window apart, d(u - s) - 2 d(u) + d(u + s), is zero on every
// planar surface whatever its slant; what remains is the matching error of
// three windows that share no pixel, whose variance is 6 sigma_d^2 when the
// three errors are independent. The median of its magnitude, divided by the
// normal distribution's 0.6745 and by sqrt(6), is sigma_d; the median ignores
// the triples that straddle a depth edge or a gross mismatch (up to half of them).

#include <opencv2/core.hpp>

#include <cstddef>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/mapping/depth_sensor_model.h"

namespace hdr_stereo::stereo {

struct DisparityNoise {
  double sigma_px = 0.0;    // standard deviation of the disparity error [pixels]; 0 without samples
  std::size_t samples = 0;  // second differences the median was taken over
};

// disparity: CV_32FC1 [pixels], NaN where invalid. stride: the distance of the
// three samples [pixels], at least the correlation window so that they share no
// pixel. Throws std::invalid_argument on another type or a stride < 1.
DisparityNoise estimateDisparityNoise(const cv::Mat& disparity, int stride);

// Second differences a frame needs for its sigma_d: the median of n samples
// has a relative standard error of about 1.25 / sqrt(n), 12.5% at 100.
constexpr std::size_t kMinNoiseSamples = 100;

// The frame's depth uncertainty for the mapper: the rig's f and B, and sigma_d
// estimated on `disparity` at a stride of the matcher's `window_size`; infinite
// (no point reliable) with fewer than kMinNoiseSamples samples.
mapping::StereoDepthUncertainty measureDepthUncertainty(const cv::Mat& disparity,
                                                        const StereoCameraModel& model,
                                                        int window_size);

// The frame's sigma_d holds for its typical pixel; a pixel's own error scales
// inversely with its window's texture energy C (the confidence): the SAD cost
// about its minimum rises with the window's summed gradient, C, while the image
// noise it competes with does not, so sigma_d(pixel) = sigma_d C_ref / C(pixel),
// with C_ref the median confidence of the frame's valid pixels (the pixels the
// frame's sigma_d is the median error of). Weakly textured windows (a surface
// washed out near saturation, a companded highlight) then carry the larger
// error they have, which the frame's median cannot show.
struct FrameDepthUncertainty {
  mapping::StereoDepthUncertainty rig;  // f, B and the frame's sigma_d
  double reference_confidence = 0.0;    // C_ref [confidence units]; 0: no valid pixel
};

// measureDepthUncertainty and C_ref of `confidence` (CV_32FC1, the matcher's,
// the disparity's size; std::invalid_argument otherwise) over the valid pixels.
FrameDepthUncertainty measureFrameDepthUncertainty(const cv::Mat& disparity,
                                                   const cv::Mat& confidence,
                                                   const StereoCameraModel& model, int window_size);

// Per pixel of `points` (CV_32FC3, left optical frame, the confidence's size;
// std::invalid_argument otherwise), row-major: its range sigma with its own
// sigma_d (above) and its footprint. Non-finite points and pixels of zero
// confidence get zeros (the mapper drops them anyway).
mapping::CloudUncertainty pixelUncertainty(const cv::Mat& points, const cv::Mat& confidence,
                                           const FrameDepthUncertainty& frame);

}  // namespace hdr_stereo::stereo
