// The dc1394 backend's logic against a fake bus (fake_dc1394_bus.h): opening
// by GUID or as one interleaved device, splitting the eyes, manual feature
// modes, absolute versus clamped raw exposure commands, retrying at the retry
// period on an injected clock, reopening after N consecutive capture failures,
// errors that name the bus, the GUIDs and the libdc1394 call; and what real
// cameras do that a simple fake does not show: rings with a
// backlog, eyes out of step, stalls, state left by other programs, byte
// order, exposure the camera did not take, delays in frames, Format7 rates,
// deep pixels, Bayer mosaics, cameras without auto mode, external trigger.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>

#include "dc1394_camera_test.h"

namespace hdr_stereo::camera {
namespace {

TEST_F(Dc1394StereoCameraTest, OpensLeftAndRightByGuidAndConfiguresVideo) {
  add(absoluteCamera(kOther, 7));
  auto right = add(absoluteCamera(kRight, 20));
  auto left = add(absoluteCamera(kLeft, 10));
  options_.video_mode = "800x600_mono8";
  options_.frame_rate = 15.0;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(camera->isOpen());
  EXPECT_TRUE(left->open);
  EXPECT_TRUE(right->open);
  EXPECT_EQ(bus_->cameras[0]->times_opened, 0);  // a camera not named is left alone
  for (const auto* eye : {left.get(), right.get()}) {
    EXPECT_TRUE(has(*eye, "iso 400"));
    EXPECT_TRUE(has(*eye, "mode 800x600_mono8"));
    EXPECT_TRUE(has(*eye, "rate 15.000000"));
    EXPECT_TRUE(has(*eye, "capture 4"));
    EXPECT_FALSE(std::any_of(eye->calls.begin(), eye->calls.end(),
                             [](const std::string& c) { return c.rfind("format7", 0) == 0; }));
  }
  // Each eye comes from its own camera, however the bus lists them.
  EXPECT_EQ(cv::mean(frame_.left)[0], 10.0);
  EXPECT_EQ(cv::mean(frame_.right)[0], 20.0);
  EXPECT_EQ(frame_.left.size(), cv::Size(64, 48));
  EXPECT_EQ(frame_.stamp_s, now_);
  EXPECT_EQ(camera->model().width, 64);  // the size the cameras really deliver
}

TEST_F(Dc1394StereoCameraTest, InterleavedDeviceIsDeinterlacedIntoLeftAndRight) {
  add(absoluteCamera(kStereo, 50))->interleaved = true;
  options_.left_guid = options_.right_guid = "";
  options_.guid = formatDc1394Guid(kStereo);
  options_.interleaved = true;
  options_.video_mode = "640x480_mono16";
  options_.interleaved_first_is_left = true;
  {
    auto camera = make();
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    EXPECT_EQ(frame_.left.size(), cv::Size(64, 48));
    EXPECT_EQ(frame_.right.size(), cv::Size(64, 48));
    EXPECT_EQ(cv::mean(frame_.left)[0], 50.0);  // first bytes (big-endian: the high ones)
    EXPECT_EQ(cv::mean(frame_.right)[0], 51.0);
  }
  options_.interleaved_first_is_left = false;
  auto swapped = make();
  ASSERT_TRUE(swapped->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(cv::mean(frame_.left)[0], 51.0);
  EXPECT_EQ(cv::mean(frame_.right)[0], 50.0);
}

TEST_F(Dc1394StereoCameraTest, Format7SetsTheRoiAndColourCoding) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  options_.video_mode = "format7_mode1";
  options_.frame_rate = 25.0;
  options_.format7_roi = {16, 8, 320, 240};
  auto camera = make();
  EXPECT_EQ(camera->model().width, 320);  // known from the ROI before opening
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(has(*left, "format7 format7_mode1 16,8 320x240 mono8"));
  // 76800 bytes a frame in 319 cycles: 241 bytes, in the camera's 8-byte units.
  EXPECT_TRUE(has(*left, "packet 248"));
  EXPECT_EQ(frame_.left.size(), cv::Size(320, 240));
}

TEST_F(Dc1394StereoCameraTest, ShutterGainAndFittedIrisGoToManual) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->features[Dc1394Feature::kIris] = rawFeature(0, 8);  // only the left has an iris
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  for (const auto* eye : {left.get(), right.get()}) {
    EXPECT_TRUE(eye->manual.at(Dc1394Feature::kShutter));
    EXPECT_TRUE(eye->manual.at(Dc1394Feature::kGain));
  }
  EXPECT_TRUE(left->manual.at(Dc1394Feature::kIris));
  EXPECT_EQ(right->manual.count(Dc1394Feature::kIris), 0u);
}

TEST_F(Dc1394StereoCameraTest, CameraWithoutManualShutterIsRefusedNamingFeatureAndGuid) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  left->features[Dc1394Feature::kShutter].manual_capable = false;
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("camera GUID 0x00b09d0100a1b2c3 (left, Fake IIDC)"), std::string::npos)
      << error_;
  EXPECT_NE(error_.find("SHUTTER has no manual mode"), std::string::npos) << error_;
  EXPECT_FALSE(left->open);  // nothing half-open is kept
  EXPECT_FALSE(camera->isOpen());
}

TEST_F(Dc1394StereoCameraTest, AbsoluteCamerasTakeUnitsClampedToTheirRange) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  right->features[Dc1394Feature::kGain] = absoluteFeature(0, 680, 1.0, 18.0);
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(camera->absoluteExposure());
  EXPECT_TRUE(left->absolute_control.at(Dc1394Feature::kShutter));
  EXPECT_TRUE(left->absolute_control.at(Dc1394Feature::kGain));
  const ExposureRange range = camera->exposureRange();  // what both cameras can do
  EXPECT_DOUBLE_EQ(range.shutter_min_s, 20e-6);
  EXPECT_DOUBLE_EQ(range.shutter_max_s, 0.066);
  EXPECT_DOUBLE_EQ(range.gain_min_db, 1.0);
  EXPECT_DOUBLE_EQ(range.gain_max_db, 18.0);
  EXPECT_EQ(range.shutter_raw_min, 1u);
  EXPECT_EQ(range.shutter_raw_max, 4095u);
  EXPECT_EQ(range.gain_raw_max, 680u);

  camera->commandExposure({0.004, 6.0});
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kShutter), 0.004);
  EXPECT_DOUBLE_EQ(right->absolute_value.at(Dc1394Feature::kGain), 6.0);
  camera->commandExposure({1.0, 30.0});  // beyond both maxima
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kShutter), 0.066);
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kGain), 18.0);
  EXPECT_DOUBLE_EQ(right->absolute_value.at(Dc1394Feature::kGain), 18.0);
  camera->commandExposure({0.0, -5.0});  // below both minima
  EXPECT_DOUBLE_EQ(right->absolute_value.at(Dc1394Feature::kShutter), 20e-6);
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kGain), 1.0);
  EXPECT_TRUE(left->raw_value.empty());
  EXPECT_DOUBLE_EQ(camera->appliedExposure().gain_db, 1.0);
}

TEST_F(Dc1394StereoCameraTest, RawCamerasTakeRegisterValuesClampedToMinMax) {
  auto left = add(rawCamera(kLeft, 10));
  auto right = add(rawCamera(kRight, 20));
  options_.frame_rate = 30.0;
  options_.raw_shutter_min_s = 1e-5;
  options_.raw_shutter_max_s = 0.0;  // raw range spans up to one frame period
  options_.raw_gain_min_db = 0.0;
  options_.raw_gain_max_db = 24.0;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_FALSE(camera->absoluteExposure());
  const ExposureRange range = camera->exposureRange();
  EXPECT_DOUBLE_EQ(range.shutter_min_s, 1e-5);
  EXPECT_DOUBLE_EQ(range.shutter_max_s, 1.0 / 30.0);
  EXPECT_EQ(range.shutter_raw_min, 1u);
  EXPECT_EQ(range.shutter_raw_max, 1001u);
  EXPECT_EQ(range.gain_raw_min, 16u);
  EXPECT_EQ(range.gain_raw_max, 64u);

  camera->commandExposure({1e-5 + 0.5 * (1.0 / 30.0 - 1e-5), 12.0});  // mid-range
  EXPECT_EQ(left->raw_value.at(Dc1394Feature::kShutter), 501u);
  EXPECT_EQ(right->raw_value.at(Dc1394Feature::kGain), 40u);
  camera->commandExposure({5.0, 100.0});
  EXPECT_EQ(left->raw_value.at(Dc1394Feature::kShutter), 1001u);
  EXPECT_EQ(left->raw_value.at(Dc1394Feature::kGain), 64u);
  camera->commandExposure({0.0, -3.0});
  EXPECT_EQ(right->raw_value.at(Dc1394Feature::kShutter), 1u);
  EXPECT_EQ(right->raw_value.at(Dc1394Feature::kGain), 16u);
  camera->commandExposure({0.01, 5.0});  // applied = the register step it rounds to
  const uint32_t gain_raw = left->raw_value.at(Dc1394Feature::kGain);
  EXPECT_EQ(gain_raw, 26u);  // 16 + 5/24 * 48 = 26
  EXPECT_DOUBLE_EQ(camera->appliedExposure().gain_db, 24.0 * (26 - 16) / 48.0);
  EXPECT_TRUE(left->absolute_value.empty());
}

TEST_F(Dc1394StereoCameraTest, EachRawCameraGetsValuesWithinItsOwnRegisterRange) {
  auto left = add(rawCamera(kLeft, 10));
  auto right = add(rawCamera(kRight, 20));
  right->features[Dc1394Feature::kGain] = rawFeature(0, 1023);  // a finer gain register
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  const ExposureRange range = camera->exposureRange();
  EXPECT_EQ(range.gain_raw_min, 16u);  // the registers both cameras have
  EXPECT_EQ(range.gain_raw_max, 64u);
  camera->commandExposure({0.01, 12.0});  // half the configured 0..24 dB span
  EXPECT_EQ(left->raw_value.at(Dc1394Feature::kGain), 40u);
  EXPECT_EQ(right->raw_value.at(Dc1394Feature::kGain), 512u);  // rint(1023 / 2)
  camera->commandExposure({0.01, 99.0});
  EXPECT_EQ(left->raw_value.at(Dc1394Feature::kGain), 64u);
  EXPECT_EQ(right->raw_value.at(Dc1394Feature::kGain), 1023u);
}

TEST_F(Dc1394StereoCameraTest, ExposureCommandedWhileClosedIsAppliedOnOpen) {
  auto camera = make();
  camera->commandExposure({0.01, 3.0});
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kShutter), 0.01);
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kGain), 3.0);
}

TEST_F(Dc1394StereoCameraTest, MissingCamerasAreNamedWithWhatIsOnTheBus) {
  add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kOther, 7));
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("no IIDC camera found on the FireWire bus (/dev/fw-fake): looked for "
                        "GUID 0x00b09d0100a1b2c4 (right); present: 0x00b09d0100a1b2c3, "
                        "0x0814436102000123"),
            std::string::npos)
      << error_;
  EXPECT_NE(error_.find("retrying every 1 s"), std::string::npos) << error_;
  EXPECT_TRUE(frame_.left.empty());
}

TEST_F(Dc1394StereoCameraTest, NoBusSaysLibdc1394CouldNotStart) {
  bus_->cannot_start = true;
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("no FireWire bus or libdc1394 could not start: dc1394_new failed"),
            std::string::npos)
      << error_;
  EXPECT_NE(error_.find("GUID 0x00b09d0100a1b2c3 (left), GUID 0x00b09d0100a1b2c4 (right)"),
            std::string::npos)
      << error_;
}

TEST_F(Dc1394StereoCameraTest, FailedConfigurationNamesCallGuidAndBus) {
  add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  right->failing_call = "dc1394_video_set_mode";
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("camera GUID 0x00b09d0100a1b2c4 (right, Fake IIDC) on FireWire bus "
                        "(/dev/fw-fake): dc1394_video_set_mode failed: Generic failure"),
            std::string::npos)
      << error_;
  EXPECT_FALSE(bus_->cameras[0]->open);  // the left one is closed again
  EXPECT_FALSE(right->open);
}

TEST_F(Dc1394StereoCameraTest, RetriesOpeningAtMostOncePerRetryPeriod) {
  auto camera = make();
  const double start = now_;
  int grabs = 0;
  // 10 s of a node grabbing as fast as it can (bounded, should grab stop waiting).
  while (now_ - start < 10.0 && grabs < 100000) {
    EXPECT_FALSE(camera->grab(&frame_, &error_));
    ++grabs;
  }
  EXPECT_EQ(bus_->enumerations, 10);             // at 0, 1, ..., 9 s
  EXPECT_GT(grabs, 10);                          // grab itself returns at least every frame period
  EXPECT_NEAR(slept_, 10.0, 1.0 / 30.0 + 1e-9);  // and waits rather than spinning
  // A camera plugged in is found at the next attempt.
  add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  bool opened = false;
  for (int i = 0; i < 40 && !opened; ++i) opened = camera->grab(&frame_, &error_);
  EXPECT_TRUE(opened) << error_;
  EXPECT_EQ(bus_->enumerations, 11);
}

TEST_F(Dc1394StereoCameraTest, RetryPeriodIsConfigurable) {
  options_.retry_period_s = 2.5;
  auto camera = make();
  const double start = now_;
  for (int i = 0; i < 100000 && now_ - start < 10.0; ++i) camera->grab(&frame_, &error_);
  EXPECT_EQ(bus_->enumerations, 4);  // at 0, 2.5, 5, 7.5 s
}

TEST_F(Dc1394StereoCameraTest, ReopensAfterMaxConsecutiveCaptureFailures) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  options_.max_consecutive_failures = 3;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  camera->commandExposure({0.01, 2.0});

  left->capture_failures = 2;  // fewer than the limit: keeps the device
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("camera GUID 0x00b09d0100a1b2c3 (left, Fake IIDC) on FireWire bus "
                        "(/dev/fw-fake): dc1394_capture_dequeue failed: Generic failure "
                        "(1 of 3 consecutive failures)"),
            std::string::npos)
      << error_;
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_TRUE(camera->grab(&frame_, &error_)) << error_;  // success resets the count
  EXPECT_EQ(left->times_opened, 1);

  left->capture_failures = 3;
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_TRUE(camera->isOpen());
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("(3 of 3 consecutive failures); closing the camera to reopen it"),
            std::string::npos)
      << error_;
  EXPECT_FALSE(camera->isOpen());
  EXPECT_FALSE(left->open);
  left->absolute_value.clear();

  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;  // reopened at once
  EXPECT_EQ(left->times_opened, 2);
  EXPECT_DOUBLE_EQ(left->absolute_value.at(Dc1394Feature::kShutter), 0.01);  // re-applied
}

TEST_F(Dc1394StereoCameraTest, FailedExposureCommandIsReportedByTheNextGrab) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  left->failing_call = "dc1394_feature_set_absolute_value";
  camera->commandExposure({0.01, 2.0});
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("(left, Fake IIDC) on FireWire bus (/dev/fw-fake): SHUTTER: "
                        "dc1394_feature_set_absolute_value failed"),
            std::string::npos)
      << error_;
  left->failing_call.clear();
  EXPECT_TRUE(camera->grab(&frame_, &error_)) << error_;
}

TEST_F(Dc1394StereoCameraTest, SixteenBitMonoKeepsItsTopByte) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->coding = right->coding = "mono16";
  left->data_depth = right->data_depth = 16;
  options_.video_mode = "640x480_mono16";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(frame_.left.type(), CV_8UC1);
  EXPECT_EQ(cv::mean(frame_.left)[0], 10.0);  // (10 * 256 + 255) >> 8
  EXPECT_EQ(cv::mean(frame_.right)[0], 20.0);
}

TEST_F(Dc1394StereoCameraTest, EyesOfDifferentSizeAreAnError) {
  add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  right->width = 32;
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("left frame 64x48 from 0x00b09d0100a1b2c3 and right frame 32x48 from "
                        "0x00b09d0100a1b2c4 differ in size"),
            std::string::npos)
      << error_;
}

TEST_F(Dc1394StereoCameraTest, CameraAutoExposureUntilTheNextCommand) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(camera->setCameraAutoExposure(&error_)) << error_;
  EXPECT_FALSE(left->manual.at(Dc1394Feature::kShutter));
  EXPECT_FALSE(left->manual.at(Dc1394Feature::kGain));
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_FALSE(frame_.true_exposure);  // the camera chooses
  camera->commandExposure({0.01, 2.0});
  EXPECT_TRUE(left->manual.at(Dc1394Feature::kShutter));
  EXPECT_TRUE(left->manual.at(Dc1394Feature::kGain));
}

// The eyes in step. A camera that loses a frame (a corrupt
// packet) would pair frame k of one eye with k + 1 of the other from then on
// if each grab just took one frame per camera.
TEST_F(Dc1394StereoCameraTest, EyeStampsAreComparedOnEveryGrabAndTheOlderFrameDropped) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  right->phase_s = 0.3 / 30.0;  // free running, out of phase by 0.3 periods
  auto camera = make();
  const double period = camera->framePeriod();
  uint64_t at_start = 0;
  for (int i = 0; i < 12; ++i) {
    if (i == 4) left->frames_to_lose = 1;
    if (i == 8) right->frames_to_lose = 2;
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    const double apart = left->delivered.back().time_s - right->delivered.back().time_s;
    EXPECT_LE(std::abs(apart), 0.5 * period) << "grab " << i;
    EXPECT_EQ(frame_.stamp_s, left->delivered.back().time_s);
    if (i == 0) at_start = camera->status().frames_dropped;  // however the first pair fell
  }
  // One for the left's loss, two for the right's.
  EXPECT_EQ(camera->status().frames_dropped - at_start, 3u);
}

// Point 1: a camera whose transmission takes long to start (or that was
// opened first) has a backlog in its ring when the other starts.
TEST_F(Dc1394StereoCameraTest, BothRingsAreEmptiedBeforeTheFirstPair) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->transmission_time_s = 0.2;  // six frames at 30 Hz: the 4-frame ring fills
  right->transmission_time_s = 0.2;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  const double period = camera->framePeriod();
  EXPECT_GT(left->lost, 0);  // the ring was full
  EXPECT_LE(std::abs(left->delivered.back().time_s - right->delivered.back().time_s), 0.5 * period);
  EXPECT_GE(frame_.stamp_s, now_ - period);        // fresh, not the backlog's oldest
  EXPECT_EQ(camera->status().frames_dropped, 0u);  // the flush did it, not the pairing
}

// Point 2: capture cannot hang. Another program switches the right camera's
// transmission off mid-run: every grab returns within the capture timeout, the
// failures count, and the reopen (which resets transmission) recovers.
TEST_F(Dc1394StereoCameraTest, StalledCameraTimesOutAndIsReopenedWithinMaxFailures) {
  add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  options_.max_consecutive_failures = 3;
  auto camera = make();
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  const double timeout = camera->captureTimeout();
  EXPECT_DOUBLE_EQ(timeout, 2.0 / 30.0 + 0.066);  // two periods and the longest shutter
  right->transmission_off_at_s = now_;
  const double stalled_at = now_;
  int failures = 0;
  while (!camera->grab(&frame_, &error_)) {
    ++failures;
    ASSERT_LE(failures, 3) << error_;
    if (failures < 3) {
      EXPECT_NE(error_.find("(right, Fake IIDC) on FireWire bus (/dev/fw-fake): no frame within"),
                std::string::npos)
          << error_;
    } else {
      EXPECT_NE(error_.find("(3 of 3 consecutive failures); closing the camera to reopen it"),
                std::string::npos)
          << error_;
    }
  }
  EXPECT_EQ(failures, 3);
  EXPECT_EQ(right->times_opened, 2);
  EXPECT_EQ(camera->status().reopens, 1);
  EXPECT_NE(camera->status().last_reopen_cause.find("no frame within"), std::string::npos);
  // Recovered within max_consecutive_failures timeouts, the reopen and a frame.
  EXPECT_LE(now_ - stalled_at, 3 * (timeout + 1.0 / 30.0) + 2 * 0.05 + 1.0 / 30.0 + 1e-9);
}

// Point 3: state another program left in the camera persists across opens.
TEST_F(Dc1394StereoCameraTest, StateLeftByAnotherProgramIsResetBeforeUse) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  left->transmitting = true;  // left sending
  left->trigger.on = true;    // and waiting for a trigger that never comes
  Dc1394FeatureInfo switchable = rawFeature(0, 1023);
  switchable.on_off_capable = true;
  left->features[Dc1394Feature::kExposure] = switchable;  // the camera's auto exposure, on
  left->features[Dc1394Feature::kGamma] = switchable;
  left->features[Dc1394Feature::kBrightness] = rawFeature(0, 255);
  left->power[Dc1394Feature::kExposure] = left->power[Dc1394Feature::kGamma] = true;
  left->manual[Dc1394Feature::kBrightness] = false;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_FALSE(left->trigger.on);
  EXPECT_FALSE(left->power.at(Dc1394Feature::kExposure));
  EXPECT_FALSE(left->power.at(Dc1394Feature::kGamma));
  EXPECT_TRUE(left->manual.at(Dc1394Feature::kBrightness));
  EXPECT_EQ(left->memory_channel_loads, 1);  // factory defaults first
  // Transmission was switched off before the ring was set up, then on for both.
  const auto off = std::find(left->calls.begin(), left->calls.end(), "transmission off");
  const auto setup = std::find(left->calls.begin(), left->calls.end(), "capture 4");
  ASSERT_NE(off, left->calls.end());
  EXPECT_LT(off, setup);
  camera.reset();
  EXPECT_FALSE(left->transmitting);  // and off again when we are done
}

// Point 4: Point Grey cameras can send 16-bit pixels little-endian (their own
// software sets it), which libdc1394 does not know; the eyes of an interleaved
// frame then swap.
TEST_F(Dc1394StereoCameraTest, ImageDataFormatIsSetBigEndianSoTheEyeOrderHolds) {
  auto stereo = add(absoluteCamera(kStereo, 50));
  stereo->interleaved = true;
  stereo->registers[kDc1394ImageDataFormatRegister] = 0x80000000u;  // present, little-endian
  options_.left_guid = options_.right_guid = "";
  options_.guid = formatDc1394Guid(kStereo);
  options_.interleaved = true;
  options_.video_mode = "640x480_mono16";
  {
    auto camera = make();
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    EXPECT_EQ(stereo->registers.at(kDc1394ImageDataFormatRegister), 0x80000001u);
    EXPECT_FALSE(camera->status().little_endian);
    EXPECT_EQ(cv::mean(frame_.left)[0], 50.0);  // the high byte's eye
    EXPECT_EQ(cv::mean(frame_.right)[0], 51.0);
  }
  // A camera that keeps little-endian: its frames are read as such.
  stereo->registers[kDc1394ImageDataFormatRegister] = 0x80000000u;
  stereo->read_only_registers.insert(kDc1394ImageDataFormatRegister);
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(camera->status().little_endian);
  EXPECT_EQ(cv::mean(frame_.left)[0], 50.0);
  EXPECT_EQ(cv::mean(frame_.right)[0], 51.0);
}

TEST_F(Dc1394StereoCameraTest, LittleEndianMono16IsAssembledInTheCamerasByteOrder) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  for (auto* eye : {left.get(), right.get()}) {
    eye->coding = "mono16";
    eye->data_depth = 16;
    eye->value16 = 0x12f0;
    eye->registers[kDc1394ImageDataFormatRegister] = 0x80000000u;
    eye->read_only_registers.insert(kDc1394ImageDataFormatRegister);
  }
  options_.video_mode = "640x480_mono16";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(cv::mean(frame_.left)[0], 0x12);  // not 0xf0, the low byte
  EXPECT_EQ(cv::mean(frame_.right)[0], 0x12);
}

// Point 5: the exposure a frame is recorded with is what the camera holds:
// rounded to its register step, or unchanged by a write libdc1394 reported as
// done (dc1394_feature_set_absolute_value in 2.2.6 always reports success).
TEST_F(Dc1394StereoCameraTest, AppliedExposureIsReadBackAfterEveryCommand) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->absolute_step[Dc1394Feature::kShutter] = right->absolute_step[Dc1394Feature::kShutter] =
      1e-5;  // finer than a register step of the 4095-step range
  options_.shutter_delay_frames = options_.gain_delay_frames = 1;
  left->shutter_delay_frames = left->gain_delay_frames = 1;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  camera->commandExposure({0.004237, 6.0});
  EXPECT_NEAR(camera->appliedExposure().shutter_s, 0.00424, 1e-12);  // the step it took
  EXPECT_EQ(camera->status().exposure_mismatches, 0u);               // a step is not a mismatch
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(frame_.true_exposure);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, left->delivered.back().exposure.shutter_s);
  EXPECT_NEAR(frame_.true_exposure->shutter_s, 0.00424, 1e-12);

  left->swallowed_calls.insert("dc1394_feature_set_absolute_value");
  camera->commandExposure({0.02, 12.0});
  EXPECT_DOUBLE_EQ(camera->appliedExposure().gain_db, 6.0);  // the camera kept its value
  EXPECT_EQ(camera->status().exposure_mismatches, 1u);
  EXPECT_NE(camera->status().last_exposure_mismatch.find(
                "(left, Fake IIDC) on FireWire bus (/dev/fw-fake): SHUTTER: wrote 0.02 s, the "
                "camera holds 0.00424 s (the write was reported as done); GAIN: wrote 12 dB, the "
                "camera holds 6 dB"),
            std::string::npos)
      << camera->status().last_exposure_mismatch;
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(frame_.true_exposure);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, left->delivered.back().exposure.gain_db);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, 6.0);
}

// Point 6: the response delay in frames, counted from the frame the command
// followed on the frames' own stamps, one delay for SHUTTER and one for GAIN.
TEST_F(Dc1394StereoCameraTest, FrameExposureCountsShutterAndGainDelaysInFrames) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  left->shutter_delay_frames = 3;
  left->gain_delay_frames = 1;
  options_.shutter_delay_frames = 3;
  options_.gain_delay_frames = 1;
  auto camera = make();
  int checked = 0;
  for (int i = 0; i < 20; ++i) {
    if (i == 10) left->frames_to_lose = 1;  // counting survives a lost frame
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    ASSERT_TRUE(frame_.true_exposure) << "grab " << i;
    const Exposure truth = left->delivered.back().exposure;
    EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, truth.shutter_s) << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, truth.gain_db) << "grab " << i;
    ++checked;
    camera->commandExposure({0.001 * (i + 1), 0.5 * (i + 1)});  // a new one every frame
  }
  EXPECT_EQ(checked, 20);
  // Three frames after the last command's, the shutter of the command before it.
  EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, 0.001 * 17);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, 0.5 * 19);
}

// The delays measured on opening: the shutter stepped, then the gain, the
// mean level watched.
TEST_F(Dc1394StereoCameraTest, ResponseDelaysAreMeasuredOnOpening) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  for (auto* eye : {left.get(), right.get()}) {
    eye->level_per_exposure = 4000.0;  // 40 grey levels at the start's 10 ms and 0 dB
    eye->shutter_delay_frames = 3;
    eye->gain_delay_frames = 1;
  }
  options_.measure_response_delay = true;  // configured 2 and 2: wrong for this camera
  auto camera = make();
  int unknown = 0;
  for (int i = 0; i < 80; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    if (!frame_.true_exposure) ++unknown;  // while measuring
    camera->commandExposure({0.005 + 0.0001 * i, 0.1 * i});
  }
  EXPECT_GT(unknown, 20);
  EXPECT_LT(unknown, 60);
  EXPECT_EQ(camera->status().shutter_delay_frames, 3);
  EXPECT_EQ(camera->status().gain_delay_frames, 1);
  EXPECT_EQ(camera->status().delay_measurement,
            "left SHUTTER 3 frames; right SHUTTER 3 frames; left GAIN 1 frames; right GAIN 1 "
            "frames");
  EXPECT_TRUE(camera->status().delays_measured);
  // From then on, the frames' exposures are right with the measured delays.
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    ASSERT_TRUE(frame_.true_exposure);
    EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, left->delivered.back().exposure.shutter_s);
    EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, left->delivered.back().exposure.gain_db);
    camera->commandExposure({0.004 + 0.001 * i, 0.5 * i});
  }
}

TEST_F(Dc1394StereoCameraTest, ADarkSceneKeepsTheConfiguredDelays) {
  add(absoluteCamera(kLeft, 0));  // lens cap on: the level never moves
  add(absoluteCamera(kRight, 0));
  options_.measure_response_delay = true;
  options_.shutter_delay_frames = 4;
  options_.gain_delay_frames = 2;
  auto camera = make();
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(camera->status().shutter_delay_frames, 4);
  EXPECT_EQ(camera->status().gain_delay_frames, 2);
  EXPECT_FALSE(camera->status().delays_measured);
  EXPECT_NE(camera->status().delay_measurement.find(
                "SHUTTER: the level moved only 0 grey levels (scene too dark or too bright)"),
            std::string::npos)
      << camera->status().delay_measurement;
  EXPECT_TRUE(frame_.true_exposure);
}

// Point Grey's embedded image information: each frame carries the SHUTTER and
// GAIN registers it was taken with, which decide its exposure even when the
// configured delays are wrong.
TEST_F(Dc1394StereoCameraTest, EmbeddedShutterAndGainDecideTheFramesExposure) {
  for (const bool embedded : {true, false}) {
    bus_->cameras.clear();
    auto left = add(absoluteCamera(kLeft, 10));
    add(absoluteCamera(kRight, 20));
    left->shutter_delay_frames = 3;
    left->gain_delay_frames = 2;
    if (embedded) left->registers[kDc1394FrameInfoRegister] = kDc1394RegisterPresent;
    options_.shutter_delay_frames = options_.gain_delay_frames = 1;  // wrong for this camera
    auto camera = make();
    int wrong = 0;
    for (int i = 0; i < 20; ++i) {
      ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
      ASSERT_TRUE(frame_.true_exposure);
      const Exposure truth = left->delivered.back().exposure;
      if (frame_.true_exposure->shutter_s != truth.shutter_s ||
          frame_.true_exposure->gain_db != truth.gain_db) {
        ++wrong;
      }
      camera->commandExposure({0.001 * (i + 1), 0.5 * (i + 1)});
    }
    EXPECT_EQ(camera->status().embedded_exposure, embedded);
    if (embedded) {
      EXPECT_EQ(left->registers.at(kDc1394FrameInfoRegister),
                kDc1394RegisterPresent | kDc1394EmbedGain | kDc1394EmbedShutter |
                    kDc1394EmbedFrameCounter);
      EXPECT_EQ(wrong, 0);
    } else {
      EXPECT_GT(wrong, 10);  // the count alone, with the wrong delays
    }
  }
}

// Point 7: a Format7 camera without absolute FRAME_RATE runs at the rate its
// packet size gives, whatever was asked for.
TEST_F(Dc1394StereoCameraTest, Format7FrameRateIsReadBackFromTheCamera) {
  auto left = add(rawCamera(kLeft, 10));
  auto right = add(rawCamera(kRight, 20));
  left->fixed_rate_hz = right->fixed_rate_hz = 20.0;
  options_.video_mode = "format7_mode0";
  options_.frame_rate = 30.0;
  auto camera = make();
  EXPECT_DOUBLE_EQ(camera->framePeriod(), 1.0 / 30.0);  // nominal until it opens
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_DOUBLE_EQ(camera->framePeriod(), 1.0 / 20.0);
  EXPECT_DOUBLE_EQ(camera->status().frame_rate_hz, 20.0);
  EXPECT_NE(camera->status().frame_rate_note.find("asked for 30 Hz, the camera runs at 20 Hz"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(camera->exposureRange().shutter_max_s, 1.0 / 20.0);  // raw span: one period
  const double first = frame_.stamp_s;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_NEAR(frame_.stamp_s - first, 5 * camera->framePeriod(), 1e-9);
  EXPECT_EQ(camera->status().frames_dropped, 0u);
}

// Point 8: a 12-bit camera in a 16-bit mode: values up to 4095.
TEST_F(Dc1394StereoCameraTest, DeepMonoIsShiftedByItsDataDepth) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->coding = right->coding = "mono16";
  left->data_depth = right->data_depth = 12;
  left->value16 = 0x0abc;
  right->value16 = 0x0fff;  // full scale
  options_.video_mode = "640x480_mono16";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(cv::mean(frame_.left)[0], 0xab);  // 0xabc >> 4, not 0xabc >> 8
  EXPECT_EQ(cv::mean(frame_.right)[0], 255.0);
}

// Point 9: a colour sensor's mosaic is demosaiced before it is made grey. A
// uniform colour then gives a uniform grey, not the filter's checkerboard.
TEST_F(Dc1394StereoCameraTest, BayerMosaicIsDemosaicedBeforeGrey) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  for (auto* eye : {left.get(), right.get()}) {
    eye->bayer = "rggb";
    eye->colour = cv::Vec3b(200, 100, 40);  // r, g, b
  }
  left->registers[kDc1394BayerTileMappingRegister] = 0x52474742u;  // Point Grey's "RGGB"
  right->coding = "raw8";  // Format7 raw: libdc1394's colour filter says
  options_.video_mode = "format7_mode0";
  options_.format7_color_coding = "raw8";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(camera->status().bayer, "rggb");
  const double grey = 0.299 * 200 + 0.587 * 100 + 0.114 * 40;  // cvtColor's luma weights
  for (const cv::Mat* eye : {&frame_.left, &frame_.right}) {
    const cv::Mat inner = (*eye)(cv::Rect(2, 2, eye->cols - 4, eye->rows - 4));
    cv::Scalar mean, deviation;
    cv::meanStdDev(inner, mean, deviation);
    EXPECT_NEAR(mean[0], grey, 1.0);
    EXPECT_LT(deviation[0], 1.0);  // the mosaic itself has a deviation of about 60
  }
}

// Point 10: a camera without auto SHUTTER refuses the camera's auto exposure
// without closing the cameras, on the switch and on every reopen.
TEST_F(Dc1394StereoCameraTest, CameraWithoutAutoModeStaysOpenAndManual) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  left->features[Dc1394Feature::kShutter].auto_capable = false;
  auto camera = make();
  ASSERT_TRUE(camera->setCameraAutoExposure(&error_));  // not open yet: asked for
  EXPECT_TRUE(camera->cameraAutoExposure());
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;  // opens, though auto is refused
  EXPECT_TRUE(camera->isOpen());
  EXPECT_FALSE(camera->cameraAutoExposure());  // camera_node falls back to its own
  EXPECT_NE(camera->status().auto_exposure_error.find(
                "(left, Fake IIDC) on FireWire bus (/dev/fw-fake): SHUTTER has no auto mode"),
            std::string::npos)
      << camera->status().auto_exposure_error;
  EXPECT_TRUE(left->manual.at(Dc1394Feature::kShutter));
  EXPECT_FALSE(has(*left, "SHUTTER auto"));
  EXPECT_TRUE(frame_.true_exposure);  // manual: known
  EXPECT_FALSE(camera->setCameraAutoExposure(&error_));
  EXPECT_NE(error_.find("SHUTTER has no auto mode (dc1394_feature_get): exposure stays manual"),
            std::string::npos)
      << error_;
  EXPECT_TRUE(camera->isOpen());
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(left->times_opened, 1);
}

// External trigger: both cameras expose on the same edge, whatever their phase.
TEST_F(Dc1394StereoCameraTest, ExternalTriggerPutsBothEyesOnTheSameEdge) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  fake::FakeTriggerPulses pulses;
  pulses.source = 2;
  pulses.period_s = 1.0 / 30.0;
  pulses.phase_s = 0.004;
  left->pulses = right->pulses = &pulses;
  right->phase_s = 0.45 / 30.0;  // what they would do free running
  options_.external_trigger = true;
  options_.trigger_source = 2;
  auto camera = make();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    EXPECT_EQ(left->delivered.back().time_s, right->delivered.back().time_s);
  }
  EXPECT_TRUE(left->trigger.on);
  EXPECT_EQ(right->trigger.source, 2);
  // Wired to another input: no edges, so no frames, and no hang either.
  pulses.source = 0;
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("no frame within"), std::string::npos) << error_;
}

TEST_F(Dc1394StereoCameraTest, InvalidOptionsAreRejectedAtConstruction) {
  options_.left_guid = "not-a-guid";
  EXPECT_THROW(make(), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::camera
