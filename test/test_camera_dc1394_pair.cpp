// The dc1394 backend with a real pair's troubles, on the fake bus: two Format7
// cameras sharing one bus's isochronous bandwidth, each eye with its own
// read-back, delays and embedded registers, writes that take bus time and a
// ring with a backlog, an external trigger setting the period, a camera
// without trigger source selection, another vendor's registers, frames
// shifted by lost packets, and the features memory channel 0 leaves in auto.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "dc1394_camera_test.h"
#include "hdr_stereo/camera/dc1394_format7.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_transition.h"

namespace hdr_stereo::camera {
namespace {

class Dc1394PairTest : public Dc1394StereoCameraTest {
 protected:
  // A Format7 camera with a FRAME_RATE feature in absolute units, switched
  // off (as Point Grey's defaults leave it: the packet size sets the rate).
  std::shared_ptr<FakeCamera> format7Camera(uint64_t guid, uint8_t pixel) {
    auto camera = absoluteCamera(guid, pixel);
    Dc1394FeatureInfo rate = absoluteFeature(1, 4095, 1.0, 60.0);
    rate.on_off_capable = true;
    camera->features[Dc1394Feature::kFrameRate] = rate;
    camera->absolute_value[Dc1394Feature::kFrameRate] = 60.0;
    return add(camera);
  }

  void format7At(double hz, int width, int height) {
    options_.video_mode = "format7_mode0";
    options_.frame_rate = hz;
    options_.format7_roi = {0, 0, width, height};
  }
};

// The acceptance case: 640x480 mono8 at 25 Hz, two cameras, one 400 Mb/s bus.
TEST_F(Dc1394PairTest, TwoFormat7CamerasAt25HzShareOneBus) {
  auto left = format7Camera(kLeft, 10);
  auto right = format7Camera(kRight, 20);
  format7At(25.0, 640, 480);
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  // 307200 bytes in 8000 / 25 - 1 = 319 cycles: 963 bytes, 968 in the camera's
  // 8-byte units; libdc1394 books (968 / 4 + 3) x 4 = 980 units for each.
  for (const auto* eye : {left.get(), right.get()}) {
    EXPECT_TRUE(has(*eye, "packet 968"));
    EXPECT_EQ(eye->booked_units, 980);
  }
  EXPECT_EQ(bus_->iso.units_free, kDc1394BusUnitsPerCycle - 2 * 980);
  EXPECT_EQ(camera->status().format7_packets,
            "968-byte packets (25.1 Hz), 980 bandwidth units per camera, 1960 of 4915 for 2 "
            "cameras");
  const double first = frame_.stamp_s;
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    EXPECT_EQ(frame_.left.size(), cv::Size(640, 480));
    EXPECT_EQ(cv::mean(frame_.right)[0], 20.0);
  }
  EXPECT_NEAR(frame_.stamp_s - first, 10 * 0.04, 1e-9);
  EXPECT_EQ(camera->status().frames_dropped, 0u);
}

// FRAME_RATE is powered on before its value is set: off, the camera runs at
// what its packets carry (8000 / 318 cycles = 25.16 Hz), not at 25 Hz.
TEST_F(Dc1394PairTest, Format7FrameRateFeatureIsPoweredOnAndSet) {
  auto left = format7Camera(kLeft, 10);
  format7Camera(kRight, 20);
  format7At(25.0, 640, 480);
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(left->power[Dc1394Feature::kFrameRate]);
  EXPECT_TRUE(left->manual[Dc1394Feature::kFrameRate]);
  EXPECT_DOUBLE_EQ(left->absolute_value[Dc1394Feature::kFrameRate], 25.0);
  EXPECT_DOUBLE_EQ(camera->framePeriod(), 0.04);
  EXPECT_TRUE(camera->status().frame_rate_note.empty()) << camera->status().frame_rate_note;
}

// A rate the bus cannot carry for two cameras: what was needed, what fits.
TEST_F(Dc1394PairTest, ARateTheBusCannotCarrySaysWhatItNeededAndWhatFits) {
  auto left = format7Camera(kLeft, 10);
  format7Camera(kRight, 20);
  format7At(80.0, 640, 480);
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  // 307200 bytes in 8000 / 80 - 1 = 99 cycles: 3104-byte packets, (776 + 3) x 4
  // = 3116 units each. Half the bus, 2457 units, books 611 quadlets of payload:
  // 2444 bytes, 2440 in 8-byte units, 126 packets a frame: 8000 / 127 = 62.99 Hz.
  for (const char* part :
       {"format7_packet_size auto: a frame of 307200 bytes at 80 Hz needs 3104-byte packets",
        "3116 bandwidth units per cycle per camera at iso_speed 400 Mb/s",
        "6232 for the 2 cameras on the bus, which has 4915",
        "at most 2440-byte packets fit (up to 62.9 Hz at this image size)",
        "lower frame_rate or the ROI, or set iso_speed 800 (1394b), which carries it",
        "camera GUID 0x00b09d0100a1b2c3 (left"}) {
    EXPECT_NE(error_.find(part), std::string::npos) << part << "\n in: " << error_;
  }
  EXPECT_FALSE(left->capturing);
  EXPECT_EQ(bus_->iso.units_free, kDc1394BusUnitsPerCycle);  // nothing left booked
  // What it says fits does.
  options_.frame_rate = 62.9;
  auto slower = make();
  ASSERT_TRUE(slower->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(slower->grab(&frame_, &error_)) << error_;
}

// A packet size given by hand is checked against the bus too: the camera's
// recommended (largest) packet, 4096 bytes, twice, is 8216 units of 4915.
TEST_F(Dc1394PairTest, AGivenPacketSizeIsCheckedForBothCameras) {
  format7Camera(kLeft, 10);
  format7Camera(kRight, 20);
  format7At(25.0, 640, 480);
  options_.format7_packet_size = 4096;
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("format7_packet_size 4096: a frame of 307200 bytes at 25 Hz needs "
                        "4096-byte packets: 4108 bandwidth units per cycle per camera"),
            std::string::npos)
      << error_;
  options_.format7_packet_size = 2000;  // fits: 2012 units each
  auto fitting = make();
  ASSERT_TRUE(fitting->grab(&frame_, &error_)) << error_;
  options_.format7_packet_size = 2004;  // not a multiple of the camera's 8-byte unit
  auto odd = make();
  EXPECT_FALSE(odd->grab(&frame_, &error_));
  EXPECT_NE(error_.find("format7_packet_size 2004 is not a multiple of the camera's packet "
                        "unit, 8 bytes"),
            std::string::npos)
      << error_;
}

// A Bumblebee XB3's two eyes at 1280x960, interleaved in 16-bit pixels,
// Format7 mode 3 at 15 Hz: 2457600 bytes in 532 cycles need 4624-byte
// packets, more than the 4096 a packet carries at 400 Mb/s; at 800 they fit.
TEST_F(Dc1394PairTest, InterleavedXb3NeedsIso800) {
  auto head = format7Camera(kStereo, 50);
  head->interleaved = true;
  options_.left_guid = options_.right_guid = "";
  options_.guid = formatDc1394Guid(kStereo);
  options_.interleaved = true;
  options_.video_mode = "format7_mode3";
  options_.format7_color_coding = "raw16";
  options_.format7_roi = {0, 0, 1280, 960};
  options_.frame_rate = 15.0;
  options_.bayer_pattern = "none";
  auto camera = make();
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("needs 4624-byte packets; the camera's largest at iso_speed 400 Mb/s is "
                        "4096 bytes"),
            std::string::npos)
      << error_;
  EXPECT_NE(error_.find("set iso_speed 800 (1394b), which carries it"), std::string::npos)
      << error_;
  options_.iso_speed = 800;
  auto fast = make();
  ASSERT_TRUE(fast->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(has(*head, "packet 4624"));
  EXPECT_EQ(head->booked_units, (4624 / 4 + 3) * 2);
  EXPECT_EQ(frame_.left.size(), cv::Size(1280, 960));
  EXPECT_EQ(cv::mean(frame_.right)[0], 51.0);
}

// Each eye by its own camera: the right one rounds its shutter to 1 ms and
// takes two frames where the left takes one, its writes take bus time after
// the left's, and it runs a third of a period behind. Its delays are measured
// on its own, and each eye's frames carry what that camera was really set to.
TEST_F(Dc1394PairTest, EachEyeHasItsOwnReadBackDelaysAndStamps) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  const double period = 1.0 / 30.0;
  right->phase_s = period / 3.0;
  right->absolute_step[Dc1394Feature::kShutter] = 0.001;
  right->shutter_delay_frames = right->gain_delay_frames = 2;
  left->shutter_delay_frames = left->gain_delay_frames = 1;
  left->write_time_s = right->write_time_s = 0.002;
  for (auto* eye : {left.get(), right.get()}) eye->level_per_exposure = 4000.0;
  options_.shutter_delay_frames = options_.gain_delay_frames = 1;  // wrong for the right
  options_.measure_response_delay = true;
  auto camera = make();
  for (int i = 0; i < 80; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    camera->commandExposure({0.005, 0.0});
  }
  ASSERT_TRUE(camera->status().delays_measured) << camera->status().delay_measurement;
  EXPECT_EQ(camera->status().delay_measurement,
            "left SHUTTER 1 frames; right SHUTTER 2 frames; left GAIN 1 frames; right GAIN 2 "
            "frames");
  EXPECT_EQ(camera->status().shutter_delay_frames, 2);  // the scheduler waits for the later eye
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    ASSERT_TRUE(frame_.true_exposure && frame_.true_exposure_right) << "grab " << i;
    const Exposure l = left->delivered.back().exposure, r = right->delivered.back().exposure;
    EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, l.shutter_s) << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure->gain_db, l.gain_db) << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure_right->shutter_s, r.shutter_s) << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure_right->gain_db, r.gain_db) << "grab " << i;
    EXPECT_NEAR(frame_.eye_offset_s, period / 3.0, 1e-9);
    camera->commandExposure({0.0042 + 0.0011 * i, 0.5 * i});
  }
  EXPECT_NEAR(camera->status().eye_offset_s, period / 3.0, 1e-9);
  EXPECT_NEAR(camera->appliedExposure(0).shutter_s, 0.0042 + 0.0011 * 19, 1e-12);
  EXPECT_NEAR(camera->appliedExposure(1).shutter_s, 0.025, 1e-12);  // 25.1 ms, in 1 ms steps
}

// Eyes out of step on a real pair: the right camera takes SHUTTER a frame
// after the left (3 frames, GAIN 2 on both). Bracketing under the adaptive
// scheduler, labelled by the later delay as camera_node labels them, with
// each frame's per-eye exposure from the backend (read-back, delays, frame
// info): no frame is merged or probed unless both cameras, by the fake's
// own record of what each delivered, were at the label's exposure.
struct EyesApartRun {
  int apart = 0;         // frames whose eyes were apart, by the fake's record
  int apart_seen = 0;    // of which the eyes' pictures differ (not both clipped alike)
  int missed = 0;        // eyes apart in their pictures, not tagged
  int false_alarms = 0;  // tagged apart, eyes at one exposure
  int merged = 0;
  int wrong = 0;  // merged or probed under a wrong tag
};

class Dc1394EyesApartTest : public Dc1394PairTest {
 protected:
  // `embedded`: the cameras embed SHUTTER and GAIN in their frames (else the
  // backend can only infer each eye's exposure, and `levels` decides).
  EyesApartRun run(bool embedded, exposure::EyeLevelCheck* levels) {
    EyesApartRun out;
    auto left = add(absoluteCamera(kLeft, 10));
    auto right = add(absoluteCamera(kRight, 20));
    left->shutter_delay_frames = left->gain_delay_frames = right->gain_delay_frames = 2;
    right->shutter_delay_frames = 3;
    right->phase_s = 0.4 / 30.0;
    for (auto* eye : {left.get(), right.get()}) {
      eye->level_per_exposure = 4000.0;
      if (embedded) eye->registers[kDc1394FrameInfoRegister] = kDc1394RegisterPresent;
    }
    options_.measure_response_delay = true;
    auto camera = make();
    for (int i = 0; i < 80 && !camera->status().delays_measured; ++i) {
      EXPECT_TRUE(camera->grab(&frame_, &error_)) << error_;
      camera->commandExposure({0.005, 0.0});
    }
    EXPECT_TRUE(camera->status().delays_measured) << camera->status().delay_measurement;
    EXPECT_EQ(camera->status().embedded_exposure, embedded);
    const exposure::ExposureSpace space(camera->exposureRange(), camera->framePeriod());
    exposure::SchedulerConfig config;
    config.response_delay_s = camera->status().shutter_delay_frames * camera->framePeriod();
    exposure::ExposureScheduler scheduler(config, camera->framePeriod(), space.spanDb());
    const auto near = [](const Exposure& a, const Exposure& b) {
      return std::abs(a.shutter_s - b.shutter_s) <= 0.01 * b.shutter_s &&
             std::abs(a.gain_db - b.gain_db) <= 0.05;
    };
    // The fake's picture at an exposure (FakeCamera::pixels), black at 0 and
    // 1 and white from 254 up alike (clipped: no level to compare, no texture).
    const auto level = [&](const Exposure& e) {
      const double v =
          std::min(255.0, std::round(4000.0 * e.shutter_s * std::pow(10.0, e.gain_db / 20.0)));
      return v <= 1.0 ? 0.0 : v >= 254.0 ? 255.0 : v;
    };
    for (int i = 0; i < 300; ++i) {
      EXPECT_TRUE(camera->grab(&frame_, &error_)) << error_;
      EXPECT_EQ(frame_.left_exposure_reported, embedded);
      EXPECT_EQ(frame_.right_exposure_reported, embedded);
      auto plan = scheduler.onFrame(frame_.stamp_s);
      const auto shown =
          exposure::labelByFrameExposure(frame_, space, false, &scheduler, &plan, nullptr, levels);
      if (plan.command) camera->commandExposure(space.toExposure(*plan.command));
      const Exposure l = left->delivered.back().exposure, r = right->delivered.back().exposure;
      const bool tagged = shown.transition == exposure::ExposureTransition::kEyesApart;
      const bool seen = level(l) != level(r);
      out.apart += !near(l, r);
      out.apart_seen += seen;
      out.missed += seen && !tagged;
      out.false_alarms += tagged && near(l, r);
      EXPECT_TRUE(tagged || !(embedded ? !near(l, r) : seen)) << "grab " << i;
      const auto& label = plan.frame;
      const bool merges = label.merge.merges();
      if (label.sample_index >= 0) scheduler.onValidCount(frame_.stamp_s, 1000);
      if ((!merges && label.sample_index < 0) || !label.effective_setting) continue;
      out.merged += merges;
      const Exposure tag = space.toExposure(*label.effective_setting);
      // With the read-back: at the tag's exposure. From the levels alone: the
      // pictures the tag's exposure gives (eyes clipped alike are one pair).
      const bool right_tag = embedded ? near(l, tag) && near(r, tag)
                                      : level(l) == level(tag) && level(r) == level(tag);
      out.wrong += !right_tag;
      EXPECT_TRUE(right_tag) << "grab " << i << " tagged " << *label.effective_setting << ": left "
                             << l.shutter_s << " s " << l.gain_db << " dB, right " << r.shutter_s
                             << " s " << r.gain_db << " dB";
    }
    return out;
  }
};

TEST_F(Dc1394EyesApartTest, FramesWithTheEyesApartAreNeverMergedOrProbed) {
  const auto out = run(true, nullptr);
  EXPECT_GE(out.apart, 50);   // the case is there
  EXPECT_GE(out.merged, 20);  // and frames still merge
  EXPECT_EQ(out.wrong, 0);
  RecordProperty("eyes_apart", out.apart);
  RecordProperty("merged", out.merged);
}

// The same pair without embedded frame info: each eye's exposure is only
// inferred from the writes and the delays, so the eyes' levels tell them apart.
TEST_F(Dc1394EyesApartTest, WithoutFrameInfoTheLevelsKeepEyesApartFramesOut) {
  exposure::EyeLevelCheck levels;
  const auto out = run(false, &levels);
  EXPECT_GE(out.apart_seen, 50);
  EXPECT_GE(out.merged, 20);
  EXPECT_EQ(out.wrong, 0);
  RecordProperty("eyes_apart", out.apart);
  RecordProperty("eyes_apart_in_their_pictures", out.apart_seen);
  RecordProperty("missed", out.missed);
  RecordProperty("false_alarms", out.false_alarms);
  RecordProperty("merged", out.merged);
  std::printf("eyes apart %d (%d in their pictures), missed %d, false alarms %d, merged %d\n",
              out.apart, out.apart_seen, out.missed, out.false_alarms, out.merged);
}

// A consumer slower than the camera: frames pile up in the ring. A command
// follows the newest frame taken, not the oldest delivered, so the frames
// already in the ring keep the exposure they were taken with.
TEST_F(Dc1394PairTest, FramesAlreadyInTheRingKeepTheExposureTheyWereTakenWith) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->shutter_delay_frames = right->shutter_delay_frames = 2;
  left->gain_delay_frames = right->gain_delay_frames = 2;
  options_.dma_buffers = 8;
  auto camera = make();
  int behind = 0;
  for (int i = 0; i < 24; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    ASSERT_TRUE(frame_.true_exposure && frame_.true_exposure_right) << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, left->delivered.back().exposure.shutter_s)
        << "grab " << i;
    EXPECT_DOUBLE_EQ(frame_.true_exposure_right->gain_db, right->delivered.back().exposure.gain_db)
        << "grab " << i;
    behind = std::max(behind, camera->status().frames_behind);
    camera->commandExposure({0.001 * (i + 1), 0.5 * (i + 1)});
    if (i % 4 == 0) clock_.sleep(4.5 / 30.0);  // the consumer falls behind now and then
  }
  // Visible: 3 frames newer than the one delivered after each pause. (The
  // estimate takes a frame's sending time, a period here, off its age; the
  // fake's frames arrive whole at their stamp, so it counts one low.)
  EXPECT_GE(behind, 2);
}

// A consumer at half the camera's rate: the ring fills, every other frame is
// lost, and the frames delivered are two periods apart. That is not the
// camera's period: it keeps the one read back.
TEST_F(Dc1394PairTest, ASlowConsumerDoesNotHalveTheMeasuredRate) {
  add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  auto camera = make();
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
    clock_.sleep(2.0 / 30.0);
  }
  EXPECT_GE(camera->status().frames_behind, 2);
  EXPECT_DOUBLE_EQ(camera->framePeriod(), 1.0 / 30.0);
  EXPECT_TRUE(camera->status().frame_rate_note.empty()) << camera->status().frame_rate_note;
}

// Triggered at 5 Hz while frame_rate says 30: the period, the capture timeout
// and the frame counting follow the trigger.
TEST_F(Dc1394PairTest, TriggerSetsTheFramePeriodNotFrameRate) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  fake::FakeTriggerPulses pulses;
  pulses.period_s = 0.2;
  left->pulses = right->pulses = &pulses;
  left->shutter_delay_frames = right->shutter_delay_frames = 2;
  options_.shutter_delay_frames = 2;
  options_.external_trigger = true;
  auto camera = make();
  int unknown = 0;
  for (int i = 0; i < 24; ++i) {
    ASSERT_TRUE(camera->grab(&frame_, &error_)) << "grab " << i << ": " << error_;
    if (!frame_.true_exposure) {
      ++unknown;  // not counted on frame_rate's period while the trigger's is measured
    } else {
      EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, left->delivered.back().exposure.shutter_s)
          << "grab " << i;
    }
    camera->commandExposure({0.001 * (i + 1), 0.0});
  }
  EXPECT_EQ(unknown, static_cast<int>(Dc1394FramePeriod::kIntervals));
  EXPECT_NEAR(camera->framePeriod(), 0.2, 1e-9);
  EXPECT_NEAR(camera->status().measured_period_s, 0.2, 1e-9);
  EXPECT_NEAR(camera->captureTimeout(), 2 * 0.2 + camera->exposureRange().shutter_max_s, 1e-9);
  EXPECT_NE(camera->status().frame_rate_note.find("the trigger"), std::string::npos);
}

// A camera without source selection (IIDC before 1.31) takes its one input:
// the source is not written; asking for another input is refused by name.
TEST_F(Dc1394PairTest, CameraWithoutTriggerSourceSelectionOpensTriggered) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  left->trigger_sources.clear();
  fake::FakeTriggerPulses pulses;
  left->pulses = right->pulses = &pulses;
  options_.external_trigger = true;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(left->trigger.on);
  EXPECT_FALSE(left->trigger.select_source);
  EXPECT_TRUE(right->trigger.select_source);
  options_.trigger_source = 2;
  auto other = make();
  EXPECT_FALSE(other->grab(&frame_, &error_));
  EXPECT_NE(error_.find("trigger_source 2 asked for, but the camera has no source selection"),
            std::string::npos)
      << error_;
}

// Another vendor's camera with registers at Point Grey's offsets: left alone.
TEST_F(Dc1394PairTest, PointGreyRegistersAreLeftAloneOnOtherVendorsCameras) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  left->vendor_id = 0x000a47;  // another OUI
  const uint32_t theirs = kDc1394RegisterPresent | 0x1234u;
  for (const uint64_t offset : {kDc1394ImageDataFormatRegister, kDc1394FrameInfoRegister,
                                kDc1394BayerTileMappingRegister}) {
    left->registers[offset] = theirs;
  }
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  for (const auto& [offset, value] : left->registers) EXPECT_EQ(value, theirs) << offset;
  EXPECT_FALSE(camera->status().embedded_exposure);
  EXPECT_FALSE(camera->status().little_endian);
  for (const auto& call : left->calls) EXPECT_EQ(call.rfind("register ", 0), std::string::npos);
}

// A lost packet shifts a frame's bytes, which juju does not notice: the
// embedded frame counter then disagrees with the stamps, and the frame is
// refused instead of reaching the matcher with misread exposure registers.
TEST_F(Dc1394PairTest, ShiftedFramesAreCaughtByTheEmbeddedFrameCounter) {
  auto left = add(absoluteCamera(kLeft, 10));
  auto right = add(absoluteCamera(kRight, 20));
  for (auto* eye : {left.get(), right.get()}) {
    eye->registers[kDc1394FrameInfoRegister] = kDc1394RegisterPresent;
  }
  auto camera = make();
  for (int i = 0; i < 12; ++i) ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  right->frames_to_shift = 1;
  EXPECT_FALSE(camera->grab(&frame_, &error_));
  EXPECT_NE(error_.find("(right, Fake IIDC)"), std::string::npos) << error_;
  EXPECT_NE(error_.find("frame corrupt: embedded frame counter"), std::string::npos) << error_;
  EXPECT_EQ(camera->status().corrupt_frames, 1u);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(camera->status().corrupt_frames, 1u);  // the frames after it are whole
}

// Memory channel 0 leaves everything in auto on Point Grey cameras: white
// balance and sharpness are taken out of the camera's hands too.
TEST_F(Dc1394PairTest, WhiteBalanceAndSharpnessAreTakenOutOfAuto) {
  auto left = add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  for (const auto feature : {Dc1394Feature::kWhiteBalance, Dc1394Feature::kSharpness}) {
    left->features[feature] = rawFeature(0, 1023);
    left->manual[feature] = false;
  }
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_TRUE(left->manual[Dc1394Feature::kWhiteBalance]);
  EXPECT_TRUE(left->manual[Dc1394Feature::kSharpness]);
}

// A camera that says data depth 12 but sends its values aligned to the top of
// the 16 bits (as Point Grey's Y16 does): mid-grey stays mid-grey.
TEST_F(Dc1394PairTest, MsbAlignedTwelveBitMonoKeepsItsTopByte) {
  for (auto* eye : {add(absoluteCamera(kLeft, 0)).get(), add(absoluteCamera(kRight, 0)).get()}) {
    eye->coding = "mono16";
    eye->data_depth = 12;
    eye->value16 = 0x8000;  // 2048 << 4
  }
  options_.video_mode = "640x480_mono16";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(cv::mean(frame_.left)[0], 128.0);
}

}  // namespace
}  // namespace hdr_stereo::camera
