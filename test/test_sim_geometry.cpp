// Stereo geometry of the simulator: true stereo from two viewpoints, and
// ground truth consistent with z = f * B / d.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo {
namespace {

std::string scenePath(const std::string& name) {
  return sim::shippedScenesDirectory() + "/" + name + ".yaml";
}

float sampleBilinear(const cv::Mat1b& image, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const double fu = u - u0, fv = v - v0;
  const double top = image(v0, u0) * (1 - fu) + image(v0, u0 + 1) * fu;
  const double bottom = image(v0 + 1, u0) * (1 - fu) + image(v0 + 1, u0 + 1) * fu;
  return static_cast<float>(top * (1 - fv) + bottom * fv);
}

float sampleBilinear(const cv::Mat1f& image, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const double fu = u - u0, fv = v - v0;
  const double top = image(v0, u0) * (1 - fu) + image(v0, u0 + 1) * fu;
  const double bottom = image(v0 + 1, u0) * (1 - fu) + image(v0 + 1, u0 + 1) * fu;
  return static_cast<float>(top * (1 - fv) + bottom * fv);
}

struct WarpResult {
  double mean_abs_error = 0.0;   // noisy 8-bit images [grey levels]
  double luminance_error = 0.0;  // noise-free luminance, relative to its mean
  double compared_fraction = 0.0;
};

// Warps the right image into the left by the left ground-truth disparity,
// comparing where the left point is also the surface the right eye sees.
WarpResult warpRightToLeft(camera::SimStereoCamera* cam, const camera::StereoFrame& frame,
                           float disparity_offset = 0.0f) {
  const StereoCameraModel model = cam->model();
  const cv::Mat1f& disparity = cam->groundTruthDisparity();
  const cv::Mat1f& depth = cam->groundTruthDepth();
  cv::Mat1f right_luminance, right_depth;
  const Eigen::Isometry3d right_pose =
      *frame.world_from_camera * Eigen::Translation3d(model.baseline_m, 0.0, 0.0);
  cam->renderer().render(right_pose, model, &right_luminance, &right_depth);
  const cv::Mat1b left = frame.left, right = frame.right;
  const cv::Mat1f& left_luminance = cam->leftLuminance();
  double sum = 0.0, luminance_sum = 0.0, luminance_total = 0.0;
  long count = 0;
  for (int v = 0; v < model.height - 1; ++v) {
    for (int u = 0; u < model.width; ++u) {
      const float d = disparity(v, u) + disparity_offset;
      if (d <= 0.0f) continue;
      const double ur = u - d;
      if (ur < 0.0 || ur >= model.width - 1) continue;
      // Not occluded: the right eye's depth there is the same point's depth.
      const float zr = right_depth(v, static_cast<int>(std::lround(ur)));
      if (!std::isfinite(zr) || std::abs(zr - depth(v, u)) > 0.01f * depth(v, u)) continue;
      if (left(v, u) <= 5 || left(v, u) >= 250) continue;  // compare where exposed
      sum += std::abs(sampleBilinear(right, ur, v) - left(v, u));
      luminance_sum += std::abs(sampleBilinear(right_luminance, ur, v) - left_luminance(v, u));
      luminance_total += left_luminance(v, u);
      ++count;
    }
  }
  WarpResult result;
  result.mean_abs_error = count ? sum / count : 1e9;
  result.luminance_error = luminance_total > 0.0 ? luminance_sum / luminance_total : 1e9;
  result.compared_fraction = count / static_cast<double>(model.width * model.height);
  return result;
}

TEST(SimGeometry, RightWarpedByTrueDisparityMatchesLeft) {
  camera::SimStereoCameraOptions options;
  options.lamp_schedules["halogen"] = {{0.0, 0.0}};  // lamp off: one exposure fits
  options.initial_exposure = {0.04, 6.0};
  camera::SimStereoCamera cam(scenePath("corner_lamp"), options);
  camera::StereoFrame frame;
  std::string error;
  ASSERT_TRUE(cam.grab(&frame, &error)) << error;
  const double mean = cv::mean(frame.left)[0];
  ASSERT_GT(mean, 40.0);
  ASSERT_LT(mean, 190.0);
  const WarpResult warp = warpRightToLeft(&cam, frame);
  const WarpResult off_by_one = warpRightToLeft(&cam, frame, 1.0f);
  std::printf(
      "corner_lamp: mean |right warped - left| = %.2f grey levels over %.1f%% of "
      "pixels (image mean %.1f); noise-free luminance error %.2f%% (%.2f%% with the "
      "disparity 1 px off)\n",
      warp.mean_abs_error, 100.0 * warp.compared_fraction, mean, 100.0 * warp.luminance_error,
      100.0 * off_by_one.luminance_error);
  EXPECT_GT(warp.compared_fraction, 0.8);
  EXPECT_LT(warp.mean_abs_error, 3.0);
  EXPECT_LT(warp.luminance_error, 0.02);
  // A disparity one pixel off is clearly worse: the texture really constrains it.
  EXPECT_GT(off_by_one.luminance_error, 3.0 * warp.luminance_error);
}

// A drive with occlusions (an obstacle before a facade) and sunlit and
// shaded parts: compared where the exposure is good and both eyes see the point.
TEST(SimGeometry, RightWarpedMatchesLeftInADriveWithOcclusions) {
  camera::SimStereoCameraOptions options;
  options.initial_exposure = {0.004, 0.0};  // the carport's shade; the facade saturates
  camera::SimStereoCamera cam(scenePath("shadow_obstacle"), options);
  cam.skipFrames(static_cast<uint64_t>(cam.trajectoryDuration() / cam.framePeriod()));
  camera::StereoFrame frame;
  std::string error;
  ASSERT_TRUE(cam.grab(&frame, &error)) << error;
  const WarpResult warp = warpRightToLeft(&cam, frame);
  const WarpResult off_by_one = warpRightToLeft(&cam, frame, 1.0f);
  std::printf(
      "shadow_obstacle: mean |right warped - left| = %.2f grey levels over %.1f%% of "
      "pixels; noise-free luminance error %.2f%% (%.2f%% with the disparity 1 px off)\n",
      warp.mean_abs_error, 100.0 * warp.compared_fraction, 100.0 * warp.luminance_error,
      100.0 * off_by_one.luminance_error);
  EXPECT_GT(warp.compared_fraction, 0.2);
  EXPECT_LT(warp.mean_abs_error, 3.0);
  EXPECT_LT(warp.luminance_error, 0.02);
  EXPECT_GT(off_by_one.luminance_error, 2.0 * warp.luminance_error);
}

TEST(SimGeometry, DepthAndDisparityAgreeWithZEqualsFbOverD) {
  camera::SimStereoCamera cam(scenePath("corner_lamp"));
  camera::StereoFrame frame;
  std::string error;
  ASSERT_TRUE(cam.grab(&frame, &error));
  const StereoCameraModel model = cam.model();
  const cv::Mat1f& depth = cam.groundTruthDepth();
  const cv::Mat1f& disparity = cam.groundTruthDisparity();
  double worst = 0.0;
  for (int i = 0; i < static_cast<int>(depth.total()); ++i) {
    ASSERT_TRUE(std::isfinite(depth(i)));  // the room closes the view
    worst = std::max(worst, std::abs(depth(i) * disparity(i) - model.fx * model.baseline_m));
  }
  EXPECT_LT(worst, 1e-3 * model.fx * model.baseline_m);
  // The corner of the partitions is 3 m straight ahead at camera height.
  EXPECT_NEAR(depth(240, 320), 3.0, 0.01);
  EXPECT_NEAR(disparity(240, 320), model.fx * model.baseline_m / 3.0, 0.05);
}

TEST(SimGeometry, ReprojectedGroundTruthLiesOnThePartitions) {
  camera::SimStereoCamera cam(scenePath("corner_lamp"));
  camera::StereoFrame frame;
  std::string error;
  ASSERT_TRUE(cam.grab(&frame, &error));
  const StereoCameraModel model = cam.model();
  const cv::Mat1f& disparity = cam.groundTruthDisparity();
  // Partitions: planes through the corner (3, 0) with normals (-1, +-1, 0)/sqrt(2).
  const Eigen::Vector3d corner(3.0, 0.0, 0.0);
  const Eigen::Vector3d left_normal = Eigen::Vector3d(-1, 1, 0).normalized();
  const Eigen::Vector3d right_normal = Eigen::Vector3d(-1, -1, 0).normalized();
  double worst = 0.0;
  for (int v = 10; v < model.height; v += 20) {
    for (int u = 10; u < model.width; u += 20) {
      const Eigen::Vector3d p = *frame.world_from_camera * model.reproject(u, v, disparity(v, u));
      const Eigen::Vector3d& n = p.y() >= 0.0 ? left_normal : right_normal;
      worst = std::max(worst, std::abs(n.dot(p - corner)));
    }
  }
  EXPECT_LT(worst, 0.005);
}

}  // namespace
}  // namespace hdr_stereo
