// The simulator backend of the camera interface: frames, timing, exposure delay.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>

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

TEST(SimStereoCamera, UnknownLampInScheduleIsRejected) {
  SimStereoCameraOptions options;
  options.lamp_schedules["no_such_lamp"] = {{10.0, 20.0}};
  std::string error;
  EXPECT_EQ(SimStereoCamera::create(scenePath("corner_lamp"), options, &error), nullptr);
  EXPECT_NE(error.find("no_such_lamp"), std::string::npos) << error;
}

}  // namespace
}  // namespace hdr_stereo
