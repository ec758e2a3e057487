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

FrameDepthUncertainty measureFrameDepthUncertainty(const cv::Mat& disparity,
                                                   const cv::Mat& confidence,
                                                   const StereoCameraModel& model,
                                                   int window_size) {
  if (confidence.type() != CV_32FC1 || confidence.size() != disparity.size()) {
    throw std::invalid_argument(
        "measureFrameDepthUncertainty: the confidence must be CV_32FC1 of the disparity's size");
  }
  FrameDepthUncertainty frame;
  frame.rig = measureDepthUncertainty(disparity, model, window_size);
  std::vector<float> valid;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    const float* c = confidence.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (std::isfinite(d[u]) && c[u] > 0.0f) valid.push_back(c[u]);
    }
  }
  if (!valid.empty()) {
    auto middle = valid.begin() + static_cast<std::ptrdiff_t>(valid.size() / 2);
    std::nth_element(valid.begin(), middle, valid.end());
    frame.reference_confidence = *middle;
  }
  return frame;
}

mapping::CloudUncertainty pixelUncertainty(const cv::Mat& points, const cv::Mat& confidence,
                                           const FrameDepthUncertainty& frame) {
  if (points.type() != CV_32FC3 || confidence.type() != CV_32FC1 ||
      points.size() != confidence.size()) {
    throw std::invalid_argument(
        "pixelUncertainty: points must be CV_32FC3 and the confidence CV_32FC1 of their size");
  }
  mapping::CloudUncertainty uncertainty;
  uncertainty.reserve(points.total());
  for (int v = 0; v < points.rows; ++v) {
    const cv::Vec3f* row = points.ptr<cv::Vec3f>(v);
    const float* c = confidence.ptr<float>(v);
    for (int u = 0; u < points.cols; ++u) {
      const Eigen::Vector3f p(row[u][0], row[u][1], row[u][2]);
      if (!(c[u] > 0.0f) || !p.allFinite()) {
        uncertainty.emplace_back();
        continue;
      }
      mapping::StereoDepthUncertainty own = frame.rig;
      if (frame.reference_confidence > 0.0) {
        own.disparity_sigma_px *= frame.reference_confidence / c[u];
      }
      uncertainty.push_back(own.of(p));
    }
  }
  return uncertainty;
}

}  // namespace hdr_stereo::stereo
