// The exposure scheduler driving the simulated camera (no ROS): probe samples
// are really exposed at their setting, the grey-world baseline reaches 18%
// grey, and fixed mode holds its setting.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {
namespace {

std::string cornerLamp() {
  return std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/corner_lamp.yaml";
}

camera::SimStereoCameraOptions smallCamera() {
  camera::SimStereoCameraOptions options;
  options.width = 160;
  options.height = 120;
  return options;
}

struct Loop {
  explicit Loop(const SchedulerConfig& config)
      : camera(cornerLamp(), smallCamera()),
        space(camera.exposureRange(), camera.framePeriod()),
        scheduler(config, camera.framePeriod(), space.spanDb()) {}

  // One frame: grab, label, command. Returns the label and the true setting.
  std::pair<FramePlan, double> step() {
    camera::StereoFrame frame;
    std::string error;
    EXPECT_TRUE(camera.grab(&frame, &error)) << error;
    const FramePlan plan = scheduler.onFrame(frame.stamp_s, cv::mean(frame.left)[0] / 255.0);
    if (plan.command) camera.commandExposure(space.toExposure(*plan.command));
    return {plan, space.toSetting(*frame.true_exposure)};
  }

  camera::SimStereoCamera camera;
  ExposureSpace space;
  ExposureScheduler scheduler;
};

TEST(ExposureSimLoop, ProbeSamplesAreExposedAtTheirSetting) {
  SchedulerConfig paper;
  paper.limits = LimitsMode::kPaper;
  Loop loop{paper};
  int samples = 0;
  for (int k = 0; k < 60; ++k) {
    const auto [plan, effective] = loop.step();
    if (plan.frame.settled) {
      EXPECT_NEAR(effective, *plan.frame.commanded_setting, 1e-6) << "frame " << k;
    }
    if (plan.frame.sample_index >= 0) {
      ++samples;
      loop.scheduler.onValidCount(k * loop.camera.framePeriod(), 1000);
    }
  }
  EXPECT_EQ(samples, 8);
}

// The adaptive probe commands a setting every frame: the simulator's own delay
// tells which frame shows which, and every frame's label is its true setting.
TEST(ExposureSimLoop, AdaptiveLabelsAreTheSettingsFramesWereExposedAt) {
  SchedulerConfig adaptive;
  adaptive.limits = LimitsMode::kAdaptive;
  Loop loop{adaptive};
  int samples = 0;
  for (int k = 0; k < 60; ++k) {
    const auto [plan, effective] = loop.step();
    if (!plan.frame.effective_setting) continue;
    EXPECT_NEAR(effective, *plan.frame.effective_setting, 1e-6) << "frame " << k;
    if (plan.frame.sample_index >= 0) {
      ++samples;
      // The 9th frame: a second one at the middle setting, for the re-draw rate.
      const int index = plan.frame.sample_index == 8 ? 4 : plan.frame.sample_index;
      EXPECT_NEAR(effective, probeSettings(8)[index], 1e-6);
    }
  }
  EXPECT_EQ(samples, 9);
}

TEST(ExposureSimLoop, GreyWorldAutoReachesEighteenPercentGrey) {
  SchedulerConfig config;
  config.mode = ExposureMode::kAuto;
  Loop loop(config);
  double mean = 0.0;
  for (int k = 0; k < 100; ++k) {
    camera::StereoFrame frame;
    std::string error;
    ASSERT_TRUE(loop.camera.grab(&frame, &error)) << error;
    mean = cv::mean(frame.left)[0] / 255.0;
    const FramePlan plan = loop.scheduler.onFrame(frame.stamp_s, mean);
    if (plan.command) loop.camera.commandExposure(loop.space.toExposure(*plan.command));
  }
  EXPECT_NEAR(mean, 0.18, 0.03);
}

TEST(ExposureSimLoop, FixedModeHoldsItsSetting) {
  SchedulerConfig config;
  config.mode = ExposureMode::kFixed;
  config.fixed_setting = 70.0;
  Loop loop(config);
  for (int k = 0; k < 12; ++k) loop.step();
  for (int k = 0; k < 5; ++k) {
    const auto [plan, effective] = loop.step();
    EXPECT_TRUE(plan.frame.settled);
    EXPECT_NEAR(effective, 70.0, 1e-6);
  }
}

}  // namespace
}  // namespace hdr_stereo::exposure
