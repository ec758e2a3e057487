// The Middlebury image scene: relit at >= 1000:1, consistent between views,
// and too wide for one exposure.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>

#include "hdr_stereo/sim/image_scene.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo::sim {
namespace {

const std::string kArt = std::string(HDR_STEREO_DATA_DIR) + "/middlebury/Art";

TEST(ImageScene, MissingFolderNamesTheFile) {
  try {
    ImageScene::load("/no/such/folder");
    FAIL();
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find("/no/such/folder/view1.png"), std::string::npos);
  }
}

TEST(ImageScene, EveryMiddleburySceneLoads) {
  for (const char* name : {"Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"}) {
    const ImageScene scene =
        ImageScene::load(std::string(HDR_STEREO_DATA_DIR) + "/middlebury/" + name);
    EXPECT_EQ(scene.leftLuminance().size(), scene.rightLuminance().size()) << name;
    EXPECT_GT(cv::countNonZero(scene.leftDisparity() > 0.0f), 0) << name;
    double lo, hi;
    cv::minMaxLoc(scene.leftLuminance(), &lo, &hi);
    EXPECT_GT(lo, 0.0) << name;
    EXPECT_GT(hi / lo, 1000.0) << name;
  }
}

TEST(ImageScene, LitToShadowedIlluminanceIsTheContrastRatio) {
  const ImageScene scene = ImageScene::load(kArt);
  EXPECT_EQ(scene.model().width, 463);
  EXPECT_EQ(scene.model().height, 370);
  // Luminance / albedo is illuminance / pi; compare lit and shadowed medians
  // through their ratio of luminance to the (shared) albedo distribution.
  const cv::Mat1f& lit = scene.leftLit();
  const cv::Mat1b lit_mask = lit > 0.99f, shadow_mask = lit < 0.01f;
  ASSERT_GT(cv::countNonZero(lit_mask), 10000);
  ASSERT_GT(cv::countNonZero(shadow_mask), 10000);
  const double lit_mean = cv::mean(scene.leftLuminance(), lit_mask)[0];
  const double shadow_mean = cv::mean(scene.leftLuminance(), shadow_mask)[0];
  std::printf("Art relit: mean luminance lit %.1f, shadowed %.3f cd/m^2 (ratio %.0f)\n", lit_mean,
              shadow_mean, lit_mean / shadow_mean);
  EXPECT_GT(lit_mean / shadow_mean, 300.0);  // 1000:1 illuminance, less the lamp's cosines
}

// Both views are lit by one field in 3-D: a point gets the same illuminance
// in the left and the right view (where both see it, off the shadow edge).
TEST(ImageScene, BothViewsGetTheSameIlluminanceAtAPoint) {
  const ImageScene scene = ImageScene::load(kArt);
  const cv::Mat1f& left = scene.leftIlluminance();
  const cv::Mat1f& right = scene.rightIlluminance();
  const cv::Mat1f& d_left = scene.leftDisparity();
  const cv::Mat1f& d_right = scene.rightDisparity();
  const cv::Mat1f& lit = scene.leftLit();
  double error = 0.0;
  int count = 0;
  for (int v = 0; v < left.rows; ++v) {
    for (int u = 0; u < left.cols; ++u) {
      const float d = d_left(v, u);
      const int ur = static_cast<int>(std::lround(u - d));
      if (d <= 0.0f || ur < 0 || (lit(v, u) > 0.02f && lit(v, u) < 0.98f)) continue;
      if (std::abs(d_right(v, ur) - d) > 1.0f) continue;  // occluded in the right view
      error += std::abs(std::log(right(v, ur) / left(v, u)));
      ++count;
    }
  }
  ASSERT_GT(count, 50000);
  const double mean_log_error = error / count;
  std::printf(
      "Art: mean |log(right / left illuminance)| at corresponding points = %.4f over %d "
      "pixels\n",
      mean_log_error, count);
  EXPECT_LT(mean_log_error, 0.05);  // against a 1000:1 field
}

TEST(ImageScene, OneExposureCannotCoverItButABracketCan) {
  const ImageScene scene = ImageScene::load(kArt);
  const SensorModel sensor;
  double best = 0.0;
  cv::Mat1b covered(scene.leftLuminance().size(), uint8_t{0});
  // The simulated camera's range: 20 us .. 40 ms, then 0 .. 12 dB, log-spaced.
  const double span = 2000.0 * std::pow(10.0, 12.0 / 20.0);
  for (int i = 0; i <= 24; ++i) {
    const double product = std::pow(span, i / 24.0);
    const double shutter = std::min(20e-6 * product, 0.04);
    const double gain_db = 20.0 * std::log10(20e-6 * product / shutter);
    cv::Mat1b left, right;
    scene.expose(sensor, shutter, gain_db, i, &left, &right);
    const cv::Mat1b good = (left > 5) & (left < 250);
    best = std::max(best, cv::countNonZero(good) / static_cast<double>(good.total()));
    if (i % 6 == 0) covered |= good;  // five settings across the range
  }
  const double union_fraction = cv::countNonZero(covered) / static_cast<double>(covered.total());
  std::printf("Art relit: best single exposure %.1f%%, five-exposure union %.1f%%\n", 100 * best,
              100 * union_fraction);
  EXPECT_LT(best, 0.8);
  EXPECT_GT(union_fraction, 0.95);
}

}  // namespace
}  // namespace hdr_stereo::sim
