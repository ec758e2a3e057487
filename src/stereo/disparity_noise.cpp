#include "hdr_stereo/stereo/disparity_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdr_stereo::stereo {

namespace {

// The magnitude of the normal distribution's median absolute value, 0.6745,
// times sqrt(6) (a second difference of three independent errors).
constexpr double kMedianAbsOfSecondDifference = 0.6744897501960817 * 2.449489742783178;

}  // namespace

DisparityNoise estimateDisparityNoise(const cv::Mat& disparity, int stride) {
  if (disparity.type() != CV_32FC1) {
    throw std::invalid_argument("estimateDisparityNoise: the disparity must be CV_32FC1");
  }
  if (stride < 1) {
    throw std::invalid_argument("estimateDisparityNoise: stride = " + std::to_string(stride) +
                                " must be at least 1 pixel");
  }
  std::vector<float> magnitudes;
  const int rows = disparity.rows;
  const int cols = disparity.cols;
  for (int v = 0; v < rows; ++v) {
    const float* row = disparity.ptr<float>(v);
    for (int u = stride; u + stride < cols; ++u) {
      const float second = row[u - stride] - 2.0f * row[u] + row[u + stride];
      if (std::isfinite(second)) magnitudes.push_back(std::fabs(second));
    }
  }
  for (int v = stride; v + stride < rows; ++v) {
    const float* above = disparity.ptr<float>(v - stride);
    const float* row = disparity.ptr<float>(v);
    const float* below = disparity.ptr<float>(v + stride);
    for (int u = 0; u < cols; ++u) {
      const float second = above[u] - 2.0f * row[u] + below[u];
      if (std::isfinite(second)) magnitudes.push_back(std::fabs(second));
    }
  }
  DisparityNoise noise;
  noise.samples = magnitudes.size();
  if (magnitudes.empty()) return noise;
  auto middle = magnitudes.begin() + static_cast<std::ptrdiff_t>(magnitudes.size() / 2);
  std::nth_element(magnitudes.begin(), middle, magnitudes.end());
  noise.sigma_px = *middle / kMedianAbsOfSecondDifference;
  return noise;
}

mapping::StereoDepthUncertainty measureDepthUncertainty(const cv::Mat& disparity,
                                                        const StereoCameraModel& model,
                                                        int window_size) {
  mapping::StereoDepthUncertainty rig;
  rig.focal_px = model.fx;
  rig.baseline_m = model.baseline_m;
  const DisparityNoise noise = estimateDisparityNoise(disparity, window_size);
  // Too few samples to measure: no point of the frame is taken as reliable.
  rig.disparity_sigma_px =
      noise.samples >= kMinNoiseSamples ? noise.sigma_px : std::numeric_limits<double>::infinity();
  return rig;
}

}  // namespace hdr_stereo::stereo
