// The simulator's camera presets: `ideal` reproduces the simulator as it was
// before the realism effects bit for bit; `realistic` differs.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "sim_frames_hash.h"

#include <fstream>

namespace hdr_stereo {
namespace {

using camera::SimStereoCamera;
using camera::SimStereoCameraOptions;
using camera::StereoFrame;
using sim_test::framesHash;
using sim_test::hashBytes;
using sim_test::small;

struct Baseline {
  const char* scene;
  uint64_t hash;
};

// Captured with the simulator of commit 9239d3b (before the realism effects),
// options at their defaults, at 320x240 to keep the test quick. Float rounding in
// OpenCV (resize, RNG) may differ between its versions: the hashes hold for
// the OpenCV they were captured with.
constexpr const char* kBaselineOpenCv = "4.6.0";
const Baseline kBaseline[] = {
    {"corner_lamp", 0x791169bc487ad8d1ull},
    {"shed_drive", 0x1298e201dff27149ull},
    {"shadow_obstacle", 0x914e5174957b35c8ull},
    {"loading_dock", 0xa15863906d05917aull},
    {"indoor_outdoor_indoor", 0x47dafb55a557f5f6ull},
    {"industrial_street", 0xbced2a9bf5ee6855ull},
    {"underpass", 0xa063a8dd23257848ull},
};

TEST(SimPresets, IdealIsTheFormerSimulatorBitForBit) {
  if (std::string(CV_VERSION) != kBaselineOpenCv) {
    GTEST_SKIP() << "baseline hashes are of OpenCV " << kBaselineOpenCv << ", this is "
                 << CV_VERSION;
  }
  for (const auto& baseline : kBaseline) {
    const uint64_t h = framesHash(baseline.scene, small(SimStereoCameraOptions()));
    EXPECT_EQ(h, baseline.hash) << baseline.scene;
  }
}

TEST(SimPresets, IdealPresetIsTheDefaultOptions) {
  SimStereoCameraOptions options;
  camera::applySimCameraPreset(camera::SimCameraPreset::kRealistic, &options);
  camera::applySimCameraPreset(camera::SimCameraPreset::kIdeal, &options);
  EXPECT_EQ(framesHash("corner_lamp", small(options)),
            framesHash("corner_lamp", small(SimStereoCameraOptions())));
}

TEST(SimPresets, RealisticDiffersAndNamesParse) {
  SimStereoCameraOptions options;
  camera::applySimCameraPreset(camera::parseSimCameraPreset("realistic"), &options);
  EXPECT_EQ(options.sensor.response, sim::SensorResponse::kCompanded);
  EXPECT_GT(options.glare.scatteredFraction(), 0.0);
  EXPECT_TRUE(options.rendering.indirect_light);
  EXPECT_NE(framesHash("shed_drive", small(options)),
            framesHash("shed_drive", small(SimStereoCameraOptions())));
  EXPECT_EQ(camera::parseSimCameraPreset("ideal"), camera::SimCameraPreset::kIdeal);
  try {
    camera::parseSimCameraPreset("perfect");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("realistic, ideal"), std::string::npos) << e.what();
  }
}

// A camera sliding sideways (+y, looking along +x) at `speed` past a wall
// `distance` m ahead whose left half (y > 0) glows and right half is dark.
std::string slidingPastAnEdge(double distance, double speed) {
  const std::string path = testing::TempDir() + "/sliding_edge.yaml";
  std::ofstream file(path);
  file << "objects:\n"
       << "  - {type: rectangle, emission_cd_m2: 1000, texture: {contrast: 0},\n"
       << "     origin: [" << distance << ", 0, -5], u: [0, 0, 10], v: [0, 10, 0]}\n"
       << "trajectory: {speed_mps: " << speed << ", waypoints: [\n"
       << "  {position: [0, -1, 0], yaw_deg: 0}, {position: [0, 1, 0], yaw_deg: 0}]}\n";
  return path;
}

// Pixels of row `v` strictly between 2 % and 98 % of the bright level: the
// width of the blurred edge's ramp.
int rampWidth(const cv::Mat1f& luminance, int v) {
  int count = 0;
  for (int u = 0; u < luminance.cols; ++u) {
    const float l = luminance(v, u);
    count += (l > 0.02f * 1000 && l < 0.98f * 1000) ? 1 : 0;
  }
  return count;
}

TEST(SimMotionBlur, EdgeBlursByFocalLengthTimesSpeedTimesShutterOverDepth) {
  const double distance = 2.0, speed = 1.5;
  for (const double shutter : {0.004, 0.01, 0.015}) {
    SimStereoCameraOptions options;
    options.motion_blur_step_px = 1.0;
    options.initial_exposure = {shutter, 0.0};
    SimStereoCamera camera(slidingPastAnEdge(distance, speed), options);
    camera.skipFrames(16);  // t = 0.64 s: the edge near the image centre
    StereoFrame frame;
    std::string error;
    ASSERT_TRUE(camera.grab(&frame, &error)) << error;
    const double expected = camera.model().fx * speed * shutter / distance;  // 4, 10, 15 px
    EXPECT_GE(camera.lastSubPoses(), static_cast<int>(expected));
    EXPECT_NEAR(rampWidth(camera.leftLuminance(), 240), expected, 1.5) << "shutter " << shutter;
    // The ground truth stays at the mid-shutter pose: sharp.
    SimStereoCameraOptions sharp = options;
    sharp.motion_blur_step_px = 0.0;
    SimStereoCamera reference(slidingPastAnEdge(distance, speed), sharp);
    reference.skipFrames(16);
    ASSERT_TRUE(reference.grab(&frame, &error)) << error;
    EXPECT_LE(rampWidth(reference.leftLuminance(), 240), 1);
    EXPECT_EQ(cv::norm(reference.groundTruthDepth(), camera.groundTruthDepth(), cv::NORM_INF), 0.0);
  }
}

TEST(SimMotionBlur, SubPoseSumIsTheSumOfSeparateRendersBitForBit) {
  // renderSum shades the sub-poses row by row together (for the cache); its
  // sum must be the renders' one by one, in order, exactly. Five poses over
  // a 40 ms shutter of loading_dock with the realistic renderer (walls beside
  // the path move most), the middle one given, as the camera does.
  SimStereoCameraOptions options;
  camera::applySimCameraPreset(camera::SimCameraPreset::kRealistic, &options);
  SimStereoCamera camera(sim::shippedScenesDirectory() + "/loading_dock.yaml", options);
  sim::SceneRenderer& renderer = camera.renderer();
  const double time = camera.trajectoryDuration() / 2, shutter = 0.04;
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 5; ++k) {
    poses.push_back(camera.scene().trajectory.worldFromCamera(time + shutter * (k / 4.0 - 0.5)));
  }
  cv::Mat1f centre, one;
  renderer.render(poses[2], camera.model(), &centre);
  cv::Mat1f expected(centre.size(), 0.0f);
  for (int k = 0; k < 5; ++k) {
    renderer.render(poses[k], camera.model(), &one);
    expected += one;
  }
  cv::Mat1f sum;
  renderer.renderSum(poses, {nullptr, nullptr, &centre, nullptr, nullptr}, camera.model(), &sum);
  EXPECT_EQ(hashBytes(sum), hashBytes(expected));
  EXPECT_GT(cv::norm(sum, centre * 5.0, cv::NORM_INF), 0.0);  // the poses differ
  renderer.renderSum(poses, {}, camera.model(), &sum);
  EXPECT_EQ(hashBytes(sum), hashBytes(expected));
}

TEST(SimRectificationError, RightEyeYawShiftsItsImageByFocalLengthTimesAngle) {
  // A rotation of the right eye about its y axis by a moves the image of
  // far points by fx tan(a) pixels: a disparity error all over the image.
  SimStereoCameraOptions options;
  SimStereoCamera straight(sim::shippedScenesDirectory() + "/corner_lamp.yaml", options);
  options.right_rotation_deg = Eigen::Vector3d(0.0, 0.2, 0.0);
  SimStereoCamera turned(sim::shippedScenesDirectory() + "/corner_lamp.yaml", options);
  StereoFrame frame;
  std::string error;
  ASSERT_TRUE(straight.grab(&frame, &error));
  ASSERT_TRUE(turned.grab(&frame, &error));
  const double expected = straight.model().fx * std::tan(0.2 * M_PI / 180.0);  // 4.65 px
  // The shift that best aligns the two right images (centre rows and columns).
  const cv::Rect centre(160, 120, 320, 240);
  double best_error = 1e30;
  int best_shift = 0;
  for (int shift = -10; shift <= 10; ++shift) {
    const cv::Mat a = straight.rightLuminance()(centre);
    const cv::Mat b = turned.rightLuminance()(centre + cv::Point(shift, 0));
    const double e = cv::norm(a, b, cv::NORM_L1);
    if (e < best_error) {
      best_error = e;
      best_shift = shift;
    }
  }
  // A positive rotation about y (down) turns the eye to its right: what was
  // at u appears at u - fx tan(a).
  EXPECT_EQ(best_shift, -static_cast<int>(std::lround(expected)));
}

TEST(SimSensorResponse, MatcherFindsTheTrueDisparityOnEveryResponse) {
  // corner_lamp with the lamp off (one exposure covers it), 20 ms at 6 dB:
  // the matcher works on linear, companded and gamma images alike.
  for (auto response : {sim::SensorResponse::kLinear, sim::SensorResponse::kCompanded,
                        sim::SensorResponse::kGamma}) {
    SimStereoCameraOptions options;
    options.sensor.response = response;
    options.initial_exposure = {0.02, 6.0};
    options.lamp_schedules["halogen"] = {{0.0, 0.0}};
    SimStereoCamera camera(sim::shippedScenesDirectory() + "/corner_lamp.yaml", options);
    StereoFrame frame;
    std::string error;
    ASSERT_TRUE(camera.grab(&frame, &error)) << error;
    stereo::BlockMatcher matcher;
    const stereo::DisparityImage result = matcher.compute(frame.left, frame.right);
    const cv::Mat1f& truth = camera.groundTruthDisparity();
    int valid = 0, close = 0;
    for (int v = 0; v < truth.rows; ++v) {
      for (int u = 0; u < truth.cols; ++u) {
        const float d = result.disparity.at<float>(v, u);
        if (std::isnan(d)) continue;
        ++valid;
        close += std::abs(d - truth(v, u)) <= 1.0f ? 1 : 0;
      }
    }
    const std::string name = sim::toString(response);
    EXPECT_GT(valid, static_cast<int>(truth.total() / 2)) << name;
    EXPECT_GT(close, static_cast<int>(0.95 * valid)) << name << ": " << close << " of " << valid;
  }
}

}  // namespace
}  // namespace hdr_stereo
