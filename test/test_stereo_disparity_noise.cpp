#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>

#include "hdr_stereo/stereo/disparity_noise.h"

namespace hdr_stereo::stereo {
namespace {

// A slanted plane's disparity (affine in u, v), plus independent normal noise
// of `sigma` on one pixel in `stride` (the others copy it: neighbouring windows
// share their error, as a matcher's do), a share `outliers` of gross errors.
cv::Mat planeWithNoise(double sigma, double outliers, int stride, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  cv::Mat disparity(480, 640, CV_32FC1);
  cv::Mat error(480 / stride + 1, 640 / stride + 1, CV_64FC1);
  for (int i = 0; i < error.rows; ++i) {
    for (int j = 0; j < error.cols; ++j) {
      error.at<double>(i, j) =
          uniform(random) < outliers ? 20.0 * uniform(random) - 10.0 : noise(random);
    }
  }
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      disparity.at<float>(v, u) = static_cast<float>(12.0 + 0.013 * u + 0.041 * v +
                                                     error.at<double>(v / stride, u / stride));
    }
  }
  return disparity;
}

TEST(DisparityNoise, AnExactPlaneHasNone) {
  const auto noise = estimateDisparityNoise(planeWithNoise(0.0, 0.0, 1, 1), 15);
  EXPECT_GT(noise.samples, 100000u);
  EXPECT_NEAR(noise.sigma_px, 0.0, 1e-4);
}

TEST(DisparityNoise, FindsTheSigmaOfIndependentWindows) {
  for (double sigma : {0.1, 0.25, 0.4}) {
    const auto noise = estimateDisparityNoise(planeWithNoise(sigma, 0.0, 15, 2), 15);
    EXPECT_NEAR(noise.sigma_px, sigma, 0.08 * sigma) << sigma;
  }
}

// A few gross errors (2% of the windows: 6% of the triples) move the median by
// under 8%; invalid pixels are left out.
TEST(DisparityNoise, FewGrossErrorsAndInvalidPixelsDoNotCarryIt) {
  cv::Mat disparity = planeWithNoise(0.25, 0.02, 15, 3);
  for (int v = 0; v < disparity.rows; v += 2) disparity.row(v).setTo(NAN);
  const auto noise = estimateDisparityNoise(disparity, 15);
  EXPECT_NEAR(noise.sigma_px, 0.25, 0.25 * 0.12);
  const cv::Mat none(40, 40, CV_32FC1, cv::Scalar(NAN));
  EXPECT_EQ(estimateDisparityNoise(none, 15).samples, 0u);
  EXPECT_EQ(estimateDisparityNoise(none, 15).sigma_px, 0.0);
}

TEST(DisparityNoise, RejectsOtherTypesAndStrides) {
  EXPECT_THROW(estimateDisparityNoise(cv::Mat(10, 10, CV_8UC1), 15), std::invalid_argument);
  EXPECT_THROW(estimateDisparityNoise(cv::Mat(10, 10, CV_32FC1), 0), std::invalid_argument);
}

TEST(DisparityNoise, TheDepthUncertaintyIsTheRigsWithTheMeasuredSigma) {
  const StereoCameraModel model = StereoCameraModel::reference(640, 480);
  const auto rig = measureDepthUncertainty(planeWithNoise(0.25, 0.0, 15, 4), model, 15);
  EXPECT_EQ(rig.focal_px, model.fx);
  EXPECT_EQ(rig.baseline_m, model.baseline_m);
  EXPECT_NEAR(rig.disparity_sigma_px, 0.25, 0.02);
}

}  // namespace
}  // namespace hdr_stereo::stereo
