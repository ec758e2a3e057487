// The block matcher on synthetic pairs: a known shift, textureless and clipped
// patches, the left-right check, parameter validation, statistics and reprojection.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace hdr_stereo::stereo {
namespace {

// Random texture, lightly smoothed so the SAD surface is well behaved.
cv::Mat texture(int width, int height, int seed) {
  cv::Mat image(height, width, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 20, 236);
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);
  return image;
}

// left(x) = scene(x), right(x) = scene(x + shift): disparity `shift` everywhere.
void shiftedPair(const cv::Mat& scene, int width, int shift, cv::Mat& left, cv::Mat& right) {
  left = scene.colRange(0, width).clone();
  right = scene.colRange(shift, shift + width).clone();
}

TEST(BlockMatcher, RecoversKnownShiftExactly) {
  const cv::Mat scene = texture(400, 120, 1);
  for (int shift : {0, 7, 23, 40}) {
    cv::Mat left, right;
    shiftedPair(scene, 320, shift, left, right);
    MatcherParams params;
    params.window_size = 11;
    params.num_disparities = 48;
    params.subpixel = false;
    BlockMatcher matcher(params);
    const DisparityImage result = matcher.compute(left, right);
    int valid = 0, wrong = 0, region = 0;
    for (int y = 5; y < 115; ++y) {
      for (int x = 47 + 5; x < 320 - 5; ++x) {
        ++region;
        const float d = result.disparity.at<float>(y, x);
        if (std::isnan(d)) continue;
        ++valid;
        if (d != static_cast<float>(shift)) ++wrong;
      }
    }
    EXPECT_EQ(wrong, 0) << "shift " << shift;
    EXPECT_GT(valid, 0.95 * region) << "shift " << shift;
  }
}

TEST(BlockMatcher, SubpixelStaysWithinHalfPixelOfIntegerShift) {
  const cv::Mat scene = texture(400, 120, 2);
  cv::Mat left, right;
  shiftedPair(scene, 320, 17, left, right);
  BlockMatcher matcher;  // defaults: window 15, 64 disparities, subpixel
  const DisparityImage result = matcher.compute(left, right);
  int valid = 0;
  for (int y = 0; y < result.disparity.rows; ++y) {
    for (int x = 0; x < result.disparity.cols; ++x) {
      const float d = result.disparity.at<float>(y, x);
      if (std::isnan(d)) continue;
      ++valid;
      ASSERT_LT(std::abs(d - 17.0f), 0.5f) << "at " << x << "," << y;
    }
  }
  EXPECT_GT(valid, 0.5 * (320 - 63 - 14) * (120 - 14));
}

TEST(BlockMatcher, FlatSaturatedAndBlackPatchesHaveZeroConfidenceAndNoDisparity) {
  cv::Mat scene = texture(400, 160, 3);
  const int shift = 12;
  // Patches in scene coordinates; both eyes see them, shifted by the disparity.
  const cv::Rect saturated(120, 20, 60, 60), flat(220, 20, 60, 60), black(120, 90, 60, 60);
  scene(saturated).setTo(255);
  scene(flat).setTo(128);
  scene(black).setTo(0);
  cv::Mat left, right;
  shiftedPair(scene, 340, shift, left, right);
  BlockMatcher matcher;
  const DisparityImage result = matcher.compute(left, right);
  const int half = matcher.params().window_size / 2;
  for (const cv::Rect& patch : {saturated, flat, black}) {
    // Left pixels whose whole window lies in the patch.
    for (int y = patch.y + half + 1; y < patch.y + patch.height - half - 1; ++y) {
      for (int x = patch.x + half + 1; x < patch.x + patch.width - half - 1; ++x) {
        ASSERT_EQ(result.confidence.at<float>(y, x), 0.0f) << x << "," << y;
        ASSERT_TRUE(std::isnan(result.disparity.at<float>(y, x))) << x << "," << y;
      }
    }
  }
  // A window two-thirds inside the saturated patch sees its edge (texture) but
  // is mostly clipped: still zero.
  const int y = saturated.y + saturated.height / 2;
  const int x = saturated.x + saturated.width - 1 - half / 3;
  EXPECT_EQ(result.confidence.at<float>(y, x), 0.0f);
  // Textured surroundings keep a positive confidence and the right disparity.
  EXPECT_GT(result.confidence.at<float>(150, 310), 0.0f);
  EXPECT_NEAR(result.disparity.at<float>(150, 310), shift, 0.5);
}

TEST(BlockMatcher, ConfidenceIsWindowTextureEnergy) {
  // A vertical step edge: x-Sobel responds only in the two columns beside it.
  cv::Mat left(64, 128, CV_8UC1, cv::Scalar(100));
  left.colRange(64, 128).setTo(200);
  MatcherParams params;
  params.window_size = 9;
  params.num_disparities = 16;
  BlockMatcher matcher(params);
  const DisparityImage result = matcher.compute(left, left);
  // Window over the edge: 9 rows x 2 columns x cap.
  EXPECT_FLOAT_EQ(result.confidence.at<float>(32, 64), 9.0f * 2.0f * params.prefilter_cap);
  EXPECT_FLOAT_EQ(result.confidence.at<float>(32, 20), 0.0f);
}

TEST(BlockMatcher, LeftRightCheckRemovesOcclusionMismatches) {
  // A near square (disparity 30) over a far background (disparity 10): the
  // background left of the square is occluded in the right eye.
  const cv::Mat far_scene = texture(480, 140, 4);
  const cv::Mat near_scene = texture(480, 140, 5);
  cv::Mat left = far_scene.colRange(0, 400).clone();
  cv::Mat right = far_scene.colRange(10, 410).clone();
  near_scene(cv::Rect(200, 30, 80, 80)).copyTo(left(cv::Rect(200, 30, 80, 80)));
  near_scene(cv::Rect(200, 30, 80, 80)).copyTo(right(cv::Rect(170, 30, 80, 80)));
  MatcherParams params;
  params.uniqueness_ratio = 0.0;
  params.speckle_size = 0;
  auto wrong_count = [&](bool check) {
    params.left_right_check = check;
    BlockMatcher matcher(params);
    const DisparityImage result = matcher.compute(left, right);
    int wrong = 0;
    for (int y = 40; y < 100; ++y) {
      for (int x = 80; x < 390; ++x) {
        const float d = result.disparity.at<float>(y, x);
        const float truth = (x >= 200 && x < 280) ? 30.0f : 10.0f;
        if (!std::isnan(d) && std::abs(d - truth) > 1.0f) ++wrong;
      }
    }
    return wrong;
  };
  const int without = wrong_count(false);
  const int with = wrong_count(true);
  EXPECT_GT(without, 0);
  EXPECT_LT(with, without / 2);
}

TEST(BlockMatcher, RejectsBadParametersAndInputs) {
  MatcherParams params;
  params.window_size = 14;
  EXPECT_THROW(BlockMatcher{params}, std::invalid_argument);
  params = MatcherParams();
  params.num_disparities = 40;
  EXPECT_NE(params.validate().find("num_disparities"), std::string::npos);
  params = MatcherParams();
  params.window_size = 21;
  params.prefilter_cap = 63;
  EXPECT_NE(params.validate().find("prefilter_cap"), std::string::npos);
  params = MatcherParams();
  params.texture_threshold = std::nan("");
  EXPECT_FALSE(params.validate().empty());

  BlockMatcher matcher;
  const cv::Mat a(100, 120, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(matcher.compute(a, cv::Mat(100, 121, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(matcher.compute(a, cv::Mat(100, 120, CV_8UC3)), std::invalid_argument);
  EXPECT_THROW(matcher.compute(a(cv::Rect(0, 0, 10, 10)), a(cv::Rect(0, 0, 10, 10))),
               std::invalid_argument);
}

TEST(BlockMatcher, BandsGiveTheSameResultAsOneThread) {
  const cv::Mat scene = texture(400, 200, 6);
  cv::Mat left, right;
  shiftedPair(scene, 320, 9, left, right);
  MatcherParams params;
  params.threads = 1;
  const DisparityImage one = BlockMatcher(params).compute(left, right);
  params.threads = 3;
  const DisparityImage three = BlockMatcher(params).compute(left, right);
  cv::Mat diff;
  cv::absdiff(one.confidence, three.confidence, diff);
  EXPECT_EQ(cv::countNonZero(diff), 0);
  cv::Mat d1 = one.disparity.clone(), d3 = three.disparity.clone();
  cv::patchNaNs(d1, -1.0);
  cv::patchNaNs(d3, -1.0);
  cv::absdiff(d1, d3, diff);
  EXPECT_EQ(cv::countNonZero(diff), 0);
}

TEST(DisparityStatistics, CountsValidPixelsAndMeanConfidence) {
  DisparityImage image;
  image.disparity = cv::Mat(2, 2, CV_32FC1, cv::Scalar(std::nan("")));
  image.confidence = (cv::Mat_<float>(2, 2) << 100, 200, 300, 400);
  image.disparity.at<float>(0, 1) = 5.0f;
  image.disparity.at<float>(1, 1) = 6.0f;
  const DisparityStatistics stats = computeStatistics(image, 0.25);
  EXPECT_EQ(stats.valid_count, 2u);
  EXPECT_EQ(stats.total_count, 4u);
  EXPECT_DOUBLE_EQ(stats.valid_fraction, 0.5);
  EXPECT_DOUBLE_EQ(stats.mean_confidence, 250.0);
  EXPECT_DOUBLE_EQ(stats.mean_valid_confidence, 300.0);
  EXPECT_DOUBLE_EQ(stats.processing_time_s, 0.25);
}

TEST(Reprojection, MatchesTheCameraModelAndMarksInvalidPixels) {
  const StereoCameraModel model = StereoCameraModel::reference(64, 48);
  cv::Mat disparity(48, 64, CV_32FC1, cv::Scalar(8.0f));
  disparity.at<float>(3, 4) = std::nanf("");
  disparity.at<float>(5, 6) = 0.0f;
  const cv::Mat points = reprojectTo3d(disparity, model);
  const Eigen::Vector3d expected = model.reproject(10, 20, 8.0);
  const cv::Vec3f p = points.at<cv::Vec3f>(20, 10);
  EXPECT_NEAR(p[0], expected.x(), 1e-5);
  EXPECT_NEAR(p[1], expected.y(), 1e-5);
  EXPECT_NEAR(p[2], expected.z(), 1e-4);
  EXPECT_TRUE(std::isnan(points.at<cv::Vec3f>(3, 4)[2]));
  EXPECT_TRUE(std::isnan(points.at<cv::Vec3f>(5, 6)[0]));
  EXPECT_THROW(reprojectTo3d(cv::Mat(10, 10, CV_32FC1), model), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::stereo
