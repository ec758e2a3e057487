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

TEST(DisparityNoise, APixelsSigmaFollowsItsTextureEnergy) {
  const StereoCameraModel model = StereoCameraModel::reference(640, 480);
  const cv::Mat disparity = planeWithNoise(0.25, 0.0, 15, 5);
  // Three quarters of the pixels at confidence 400, a quarter at 100 and the
  // first row at 0: the median valid confidence, C_ref, is 400.
  cv::Mat confidence(disparity.size(), CV_32FC1, cv::Scalar(400.0f));
  confidence.colRange(0, 160).setTo(100.0f);
  confidence.row(0).setTo(0.0f);
  const auto frame = measureFrameDepthUncertainty(disparity, confidence, model, 15);
  EXPECT_FLOAT_EQ(frame.reference_confidence, 400.0f);
  EXPECT_NEAR(frame.rig.disparity_sigma_px, 0.25, 0.02);

  cv::Mat points(disparity.size(), CV_32FC3, cv::Scalar(0.5f, 0.2f, 8.0f));
  points.at<cv::Vec3f>(5, 400) = cv::Vec3f(NAN, NAN, NAN);
  const auto uncertainty = pixelUncertainty(points, confidence, frame);
  ASSERT_EQ(uncertainty.size(), points.total());
  const auto at = [&](int v, int u) { return uncertainty[v * points.cols + u]; };
  const auto typical = frame.rig.of(Eigen::Vector3f(0.5f, 0.2f, 8.0f));
  // At C_ref the frame's own sigma; at a quarter of it four times that.
  EXPECT_FLOAT_EQ(at(10, 400).range_sigma_m, typical.range_sigma_m);
  EXPECT_FLOAT_EQ(at(10, 400).footprint_m, typical.footprint_m);
  EXPECT_NEAR(at(10, 50).range_sigma_m, 4.0f * typical.range_sigma_m, 1e-6);
  EXPECT_FLOAT_EQ(at(10, 50).footprint_m, typical.footprint_m);
  // No confidence or no point: nothing the mapper would use.
  EXPECT_EQ(at(0, 400).range_sigma_m, 0.0f);
  EXPECT_EQ(at(5, 400).range_sigma_m, 0.0f);
}

TEST(DisparityNoise, PixelUncertaintyRefusesMismatchedImages) {
  const StereoCameraModel model = StereoCameraModel::reference(640, 480);
  const cv::Mat disparity = planeWithNoise(0.25, 0.0, 15, 6);
  const cv::Mat confidence(disparity.size(), CV_32FC1, cv::Scalar(100.0f));
  EXPECT_THROW(measureFrameDepthUncertainty(disparity, cv::Mat(10, 10, CV_32FC1), model, 15),
               std::invalid_argument);
  EXPECT_THROW(
      measureFrameDepthUncertainty(disparity, cv::Mat(disparity.size(), CV_8UC1), model, 15),
      std::invalid_argument);
  const auto frame = measureFrameDepthUncertainty(disparity, confidence, model, 15);
  EXPECT_THROW(pixelUncertainty(cv::Mat(10, 10, CV_32FC3), confidence, frame),
               std::invalid_argument);
  EXPECT_THROW(pixelUncertainty(cv::Mat(disparity.size(), CV_32FC1), confidence, frame),
               std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::stereo
