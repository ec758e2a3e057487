// The simulator's injected camera faults and the recovery they go through
// (CaptureRecovery, the dc1394 backend's too), on scene time: a stall times
// out and is reopened, a disconnected camera is retried once per retry period
// until it is back, dropped frames leave gaps in the frame numbers, a command
// not taken leaves the exposure as it was.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "hdr_stereo/camera/capture_recovery.h"
#include "hdr_stereo/camera/sim_camera_faults.h"

namespace hdr_stereo {
namespace {

using camera::FaultySimStereoCamera;
using camera::SimCameraFaults;
using camera::SimStereoCamera;
using camera::SimStereoCameraOptions;
using camera::StereoFrame;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// corner_lamp at 25 Hz, tiny images (the faults do not depend on the images).
std::unique_ptr<FaultySimStereoCamera> faulty(const SimCameraFaults& faults, double* slept) {
  SimStereoCameraOptions options;
  options.width = 32;
  options.height = 24;
  options.frame_rate_hz = 25.0;
  auto camera = std::make_unique<SimStereoCamera>(
      std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/corner_lamp.yaml", options);
  return std::make_unique<FaultySimStereoCamera>(std::move(camera), faults,
                                                 [slept](double s) { *slept += s; });
}

TEST(SimCameraFaults, AStallTimesOutIsReopenedAndEndsOnScheduleOfSceneTime) {
  SimCameraFaults faults;
  faults.stall_at_s = 1.0;
  faults.stall_duration_s = 1.0;
  faults.max_consecutive_failures = 2;
  double slept = 0.0;
  auto camera = faulty(faults, &slept);
  StereoFrame frame;
  std::string error;
  double last_stamp = 0.0;
  int failures = 0;
  bool closing_seen = false;
  while (last_stamp < 2.5) {
    if (camera->grab(&frame, &error)) {
      EXPECT_FALSE(frame.stamp_s >= 1.0 && frame.stamp_s < 2.0) << "a frame in the stall";
      last_stamp = frame.stamp_s;
      continue;
    }
    ++failures;
    ASSERT_LT(failures, 100) << error;
    EXPECT_TRUE(contains(error,
                         "sim camera: no frame within 120.0 ms (injected stall at 1 s for "
                         "1 s)"))
        << error;
    closing_seen = closing_seen || contains(error,
                                            "(2 of 2 consecutive failures); closing the "
                                            "camera to reopen it");
  }
  // Each failed grab lets the capture timeout (3 frames) pass: 1 s / 0.12 s.
  EXPECT_EQ(failures, 9);
  EXPECT_EQ(camera->injected().stalled_grabs, 9u);
  EXPECT_TRUE(closing_seen);
  ASSERT_NE(camera->recovery(), nullptr);
  EXPECT_EQ(camera->recovery()->reopens(), 4);
  EXPECT_TRUE(contains(camera->recovery()->lastReopenCause(), "injected stall"));
  EXPECT_NEAR(slept, 9 * 0.12, 1e-9);  // the wall time a real stall would take (rate 1)
}

TEST(SimCameraFaults, ADisconnectedCameraIsRetriedEveryRetryPeriodUntilItIsBack) {
  SimCameraFaults faults;
  faults.disconnect_at_s = 1.0;
  faults.disconnect_duration_s = 2.0;
  faults.max_consecutive_failures = 3;
  faults.retry_period_s = 0.5;
  double slept = 0.0;
  auto camera = faulty(faults, &slept);
  StereoFrame frame;
  std::string error;
  int capture_failures = 0, open_failures = 0, waits = 0;
  double first_after = -1.0;
  for (int i = 0; i < 500 && first_after < 0.0; ++i) {
    if (camera->grab(&frame, &error)) {
      if (frame.stamp_s >= 1.0) first_after = frame.stamp_s;
      continue;
    }
    if (contains(error, "the camera left the bus")) ++capture_failures;
    if (contains(error,
                 "sim camera not found on the bus (injected disconnect at 1 s for 2 s); "
                 "retrying every 0.5 s")) {
      if (!camera->isOpen()) ++open_failures;
    }
    if (!contains(error, "left the bus") && !contains(error, "not found")) ++waits;
  }
  EXPECT_EQ(capture_failures, 3);  // then closed
  EXPECT_EQ(waits, 0) << error;
  // Opens at 1.12 s, then at most every 0.5 s (of scene time, counted in
  // frames: 0.52 s when rounding puts a period just short of it) until 3 s.
  EXPECT_GE(camera->injected().disconnected_grabs, 3u + 4u);
  EXPECT_LE(camera->injected().disconnected_grabs, 3u + 5u);
  EXPECT_GT(open_failures, 4);  // the waits between attempts repeat the last failure
  EXPECT_GE(first_after, 3.0);
  EXPECT_LE(first_after, 3.0 + 0.5 + 0.04 + 1e-9);
  EXPECT_EQ(camera->recovery()->reopens(), 1);
}

TEST(SimCameraFaults, DroppedFramesLeaveGapsInTheFrameNumbersTheSameForASeed) {
  SimCameraFaults faults;
  faults.drop_frames = {3, 4, 10};
  faults.drop_probability = 0.2;
  faults.seed = 5;
  double slept = 0.0;
  auto run = [&] {
    auto camera = faulty(faults, &slept);
    std::vector<uint64_t> numbers;
    StereoFrame frame;
    std::string error;
    while (numbers.empty() || numbers.back() < 60) {
      EXPECT_TRUE(camera->grab(&frame, &error)) << error;
      EXPECT_NEAR(frame.stamp_s, frame.sequence * 0.04, 1e-9);
      numbers.push_back(frame.sequence);
    }
    EXPECT_EQ(camera->injected().dropped_frames, numbers.back() + 1 - numbers.size());
    return numbers;
  };
  const auto numbers = run();
  for (uint64_t k : {3, 4, 10}) {
    EXPECT_EQ(std::count(numbers.begin(), numbers.end(), k), 0) << k;
  }
  EXPECT_LT(numbers.size(), 61u - 3u);  // the random ones too
  EXPECT_GT(numbers.size(), 30u);
  EXPECT_EQ(run(), numbers);
  EXPECT_EQ(slept, 0.0);  // a dropped frame costs its period, as the next stamp shows
}

TEST(SimCameraFaults, ACommandNotTakenLeavesTheExposureAsItWas) {
  SimCameraFaults faults;
  faults.fail_exposure_command = 2;
  double slept = 0.0;
  auto camera = faulty(faults, &slept);
  StereoFrame frame;
  std::string error;
  auto exposureAfter = [&](double shutter_s) {
    camera->commandExposure({shutter_s, 0.0});
    for (int i = 0; i < 10; ++i) EXPECT_TRUE(camera->grab(&frame, &error)) << error;
    return frame.true_exposure->shutter_s;
  };
  EXPECT_DOUBLE_EQ(exposureAfter(0.002), 0.002);
  EXPECT_DOUBLE_EQ(exposureAfter(0.008), 0.002);  // the second command is not taken
  EXPECT_DOUBLE_EQ(exposureAfter(0.008), 0.008);  // sent again, it is
  EXPECT_EQ(camera->injected().failed_exposure_commands, 1u);
}

TEST(SimCameraFaults, BadFaultsAreRefusedNamingTheField) {
  SimCameraFaults faults;
  EXPECT_EQ(faults.validate(), "");
  faults.drop_probability = 1.0;
  EXPECT_TRUE(contains(faults.validate(), "fault_drop_probability = 1 is outside [0, 0.9]"));
  faults = {};
  faults.stall_at_s = 2.0;
  EXPECT_TRUE(contains(faults.validate(), "needs fault_stall_duration > 0 s"));
  faults = {};
  faults.retry_period_s = 0.0;
  EXPECT_TRUE(contains(faults.validate(), "retry_period = 0 is outside [0.1, 60] s"));
  double slept = 0.0;
  EXPECT_THROW(faulty(faults, &slept), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo
