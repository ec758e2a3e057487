// The simulator backend of the camera interface: frames, timing, exposure delay.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo {
namespace {

using camera::Exposure;
using camera::SimStereoCamera;
using camera::SimStereoCameraOptions;
using camera::StereoFrame;

std::string scenePath(const std::string& name) {
  return std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/" + name + ".yaml";
}

TEST(SimStereoCamera, GrabsFramesAtTheFramePeriod) {
  SimStereoCamera camera(scenePath("corner_lamp"));
  EXPECT_DOUBLE_EQ(camera.framePeriod(), 0.04);
  EXPECT_EQ(camera.model().width, 640);
  StereoFrame frame;
  std::string error;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(camera.grab(&frame, &error)) << error;
    EXPECT_EQ(frame.sequence, static_cast<uint64_t>(i));
    EXPECT_DOUBLE_EQ(frame.stamp_s, 0.04 * i);
  }
  EXPECT_EQ(frame.left.type(), CV_8UC1);
  EXPECT_EQ(frame.left.size(), cv::Size(640, 480));
  EXPECT_EQ(frame.right.size(), cv::Size(640, 480));
  ASSERT_TRUE(frame.true_exposure.has_value());
  ASSERT_TRUE(frame.world_from_camera.has_value());
  EXPECT_EQ(camera.groundTruthDepth().size(), cv::Size(640, 480));
}

TEST(SimStereoCamera, ExposureTakesEffectAfterTheResponseDelay) {
  SimStereoCameraOptions options;
  options.response_delay_s = 0.2;  // 5 frames at 25 Hz
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  const Exposure initial = camera.currentExposure();
  StereoFrame frame;
  std::string error;
  const int k = 3;
  for (int i = 0; i <= k; ++i) ASSERT_TRUE(camera.grab(&frame, &error));
  camera.commandExposure({0.001, 6.0});
  for (int i = k + 1; i < k + 5; ++i) {
    ASSERT_TRUE(camera.grab(&frame, &error));
    EXPECT_DOUBLE_EQ(frame.true_exposure->shutter_s, initial.shutter_s) << "frame " << i;
  }
  ASSERT_TRUE(camera.grab(&frame, &error));
  EXPECT_EQ(frame.sequence, static_cast<uint64_t>(k + 5));
  EXPECT_DOUBLE_EQ(frame.true_exposure->shutter_s, 0.001);
  EXPECT_DOUBLE_EQ(frame.true_exposure->gain_db, 6.0);
}

// Exposure transitions: gain a frame before the shutter, a command a frame
// late on both eyes, the right eye a frame after the left; each frame says
// what each eye was exposed at.
TEST(SimStereoCamera, ShutterAndGainAndTheEyesTakeACommandOnTheirOwnFrames) {
  SimStereoCameraOptions options;
  options.width = 32;
  options.height = 24;
  options.gain_lag_frames = -1;
  options.eye_lag_probability = 1.0;
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  StereoFrame frame;
  std::string error;
  ASSERT_TRUE(camera.grab(&frame, &error));  // frame 0, then a command due at frame 5
  camera.commandExposure({0.001, 6.0});
  std::vector<Exposure> left, right;
  for (int i = 1; i <= 7; ++i) {
    ASSERT_TRUE(camera.grab(&frame, &error));
    ASSERT_TRUE(frame.true_exposure && frame.true_exposure_right);
    left.push_back(*frame.true_exposure);
    right.push_back(*frame.true_exposure_right);
  }
  // Frames 1..7: left gain at 4, shutter at 5; right a frame later each.
  for (int i = 1; i <= 7; ++i) {
    const Exposure& l = left[i - 1];
    const Exposure& r = right[i - 1];
    EXPECT_DOUBLE_EQ(l.gain_db, i >= 4 ? 6.0 : 0.0) << "frame " << i;
    EXPECT_DOUBLE_EQ(l.shutter_s, i >= 5 ? 0.001 : 0.005) << "frame " << i;
    EXPECT_DOUBLE_EQ(r.gain_db, i >= 5 ? 6.0 : 0.0) << "frame " << i;
    EXPECT_DOUBLE_EQ(r.shutter_s, i >= 6 ? 0.001 : 0.005) << "frame " << i;
  }
}

TEST(SimStereoCamera, JitterAndEyeLagHitTheirShareOfCommands) {
  SimStereoCameraOptions options;
  options.width = 32;
  options.height = 24;
  options.command_jitter_probability = 0.2;
  options.eye_lag_probability = 0.25;
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  StereoFrame frame;
  std::string error;
  // One command every 8 frames, alternating: count where each eye first shows it.
  int late = 0, apart = 0;
  const int commands = 400;
  for (int c = 0; c < commands; ++c) {
    const double shutter = c % 2 ? 0.002 : 0.004;
    camera.commandExposure({shutter, 0.0});
    int first[2] = {-1, -1};
    for (int i = 1; i <= 8; ++i) {
      ASSERT_TRUE(camera.grab(&frame, &error));
      if (first[0] < 0 && frame.true_exposure->shutter_s == shutter) first[0] = i;
      if (first[1] < 0 && frame.true_exposure_right->shutter_s == shutter) first[1] = i;
    }
    ASSERT_GE(first[0], 5);  // 5: on time (the 200 ms delay), 6: a frame late
    ASSERT_LE(first[1], 7);
    late += first[0] == 6;
    apart += first[1] != first[0];
  }
  // Binomial: 3 standard deviations of 400 draws.
  EXPECT_NEAR(late / double(commands), 0.2, 3 * std::sqrt(0.2 * 0.8 / commands));
  EXPECT_NEAR(apart / double(commands), 0.25, 3 * std::sqrt(0.25 * 0.75 / commands));
}

TEST(SimStereoCamera, ClampsExposureToItsRange) {
  SimStereoCameraOptions options;
  options.response_delay_s = 0.0;
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  camera.commandExposure({10.0, 40.0});
  StereoFrame frame;
  std::string error;
  ASSERT_TRUE(camera.grab(&frame, &error));
  EXPECT_DOUBLE_EQ(frame.true_exposure->shutter_s, camera.exposureRange().shutter_max_s);
  EXPECT_DOUBLE_EQ(frame.true_exposure->gain_db, 12.0);
  EXPECT_DOUBLE_EQ(camera.exposureRange().shutter_max_s, camera.framePeriod());
}

TEST(SimStereoCamera, SameSeedSameImages) {
  SimStereoCamera a(scenePath("corner_lamp")), b(scenePath("corner_lamp"));
  SimStereoCameraOptions other;
  other.seed = 7;
  SimStereoCamera c(scenePath("corner_lamp"), other);
  StereoFrame fa, fb, fc;
  std::string error;
  ASSERT_TRUE(a.grab(&fa, &error) && b.grab(&fb, &error) && c.grab(&fc, &error));
  EXPECT_EQ(cv::norm(fa.left, fb.left, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(fa.left, fc.left, cv::NORM_L1), 0.0);
}

// The exposure rostest's off/on/off schedule: lamp on at 10 s, off at 20 s.
TEST(SimStereoCamera, LampFollowsItsSchedule) {
  SimStereoCameraOptions options;
  options.lamp_schedules["halogen"] = sim::parseLampSchedule("10:20");
  options.initial_exposure = {0.001, 0.0};
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  StereoFrame frame;
  std::string error;
  auto meanAt = [&](double time_s) {
    camera.skipFrames(static_cast<uint64_t>(std::llround(time_s / camera.framePeriod())) -
                      camera.nextSequence());
    EXPECT_TRUE(camera.grab(&frame, &error)) << error;
    EXPECT_NEAR(frame.stamp_s, time_s, 1e-9);
    return cv::mean(frame.left(cv::Rect(0, 0, 300, 480)))[0];
  };
  const double before = meanAt(9.96), on = meanAt(10.0), still_on = meanAt(19.96),
               after = meanAt(20.0);
  EXPECT_GT(on, 20.0 * (before + 1.0));
  EXPECT_NEAR(still_on, on, 0.05 * on);
  EXPECT_NEAR(after, before, 1.0);
}

TEST(SimStereoCamera, MissingSceneFileIsAnErrorNamingIt) {
  std::string error;
  auto camera = SimStereoCamera::create("/nonexistent/scene.yaml", {}, &error);
  EXPECT_EQ(camera, nullptr);
  EXPECT_NE(error.find("/nonexistent/scene.yaml"), std::string::npos) << error;
}

TEST(SimStereoCamera, BadOptionsNameTheOption) {
  std::string error;
  SimStereoCameraOptions options;
  options.width = 0;
  EXPECT_EQ(SimStereoCamera::create(scenePath("corner_lamp"), options, &error), nullptr);
  EXPECT_NE(error.find("width"), std::string::npos) << error;
  options = SimStereoCameraOptions();
  options.response_delay_s = -1.0;
  EXPECT_EQ(SimStereoCamera::create(scenePath("corner_lamp"), options, &error), nullptr);
  EXPECT_NE(error.find("response_delay_s"), std::string::npos) << error;
  options = SimStereoCameraOptions();
  options.exposure_range.shutter_min_s = 0.0;
  EXPECT_EQ(SimStereoCamera::create(scenePath("corner_lamp"), options, &error), nullptr);
  EXPECT_NE(error.find("shutter"), std::string::npos) << error;
}

TEST(SimStereoCamera, OtherResolutionsKeepTheFieldOfView) {
  SimStereoCameraOptions options;
  options.width = 320;
  options.height = 240;
  SimStereoCamera camera(scenePath("corner_lamp"), options);
  StereoFrame frame;
  std::string error;
  ASSERT_TRUE(camera.grab(&frame, &error));
  EXPECT_EQ(frame.left.size(), cv::Size(320, 240));
  EXPECT_NEAR(camera.model().fx, 1333.333 / 2.0, 0.01);
  // The corner is still at the centre, 3 m away.
  EXPECT_NEAR(camera.groundTruthDepth()(120, 160), 3.0, 0.02);
}

TEST(SimStereoCamera, UnknownLampInScheduleIsRejected) {
  SimStereoCameraOptions options;
  options.lamp_schedules["no_such_lamp"] = {{10.0, 20.0}};
  std::string error;
  EXPECT_EQ(SimStereoCamera::create(scenePath("corner_lamp"), options, &error), nullptr);
  EXPECT_NE(error.find("no_such_lamp"), std::string::npos) << error;
}

}  // namespace
}  // namespace hdr_stereo
