// The dc1394 backend's logic against a fake bus: opening by GUID or as one
// interleaved device, splitting the eyes, manual feature modes, absolute versus
// clamped raw exposure commands, retrying at the retry period on an injected
// clock, reopening after N consecutive capture failures, and errors that name
// the bus, the GUIDs and the libdc1394 call.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>

#include "hdr_stereo/camera/dc1394_stereo_camera.h"

namespace hdr_stereo {
namespace camera {
namespace {

constexpr uint64_t kLeft = 0x00b09d0100a1b2c3ULL;
constexpr uint64_t kRight = 0x00b09d0100a1b2c4ULL;
constexpr uint64_t kStereo = 0x00b09d0100c0ffeeULL;
constexpr uint64_t kOther = 0x0814436102000123ULL;

// One camera on the fake bus; it outlives the device objects that open it.
struct FakeCamera {
  uint64_t guid = 0;
  std::map<Dc1394Feature, Dc1394FeatureInfo> features;
  std::map<Dc1394Feature, bool> manual;
  std::map<Dc1394Feature, bool> absolute_control;
  std::map<Dc1394Feature, double> absolute_value;
  std::map<Dc1394Feature, uint32_t> raw_value;
  std::vector<std::string> calls;
  std::string failing_call;  // this libdc1394 call fails
  int capture_failures = 0;  // the next this many captures fail
  uint8_t pixel = 0;         // grey level of captured frames
  int width = 64;
  int height = 48;
  int image_type = CV_8UC1;
  bool open = false;
  int times_opened = 0;
  double* clock = nullptr;  // stamps frames with the test's clock

  Dc1394Result call(const std::string& name, const std::string& what) {
    calls.push_back(what);
    if (name == failing_call) return Dc1394Result::failure(name, "Generic failure");
    return Dc1394Result::success();
  }
};

Dc1394FeatureInfo absoluteFeature(uint32_t raw_min, uint32_t raw_max, double min, double max) {
  Dc1394FeatureInfo info;
  info.available = info.manual_capable = info.auto_capable = info.absolute_capable = true;
  info.raw_min = raw_min;
  info.raw_max = raw_max;
  info.absolute_min = min;
  info.absolute_max = max;
  return info;
}

Dc1394FeatureInfo rawFeature(uint32_t raw_min, uint32_t raw_max) {
  Dc1394FeatureInfo info;
  info.available = info.manual_capable = info.auto_capable = true;
  info.raw_min = raw_min;
  info.raw_max = raw_max;
  return info;
}

std::shared_ptr<FakeCamera> absoluteCamera(uint64_t guid, uint8_t pixel) {
  auto camera = std::make_shared<FakeCamera>();
  camera->guid = guid;
  camera->pixel = pixel;
  camera->features[Dc1394Feature::kShutter] = absoluteFeature(1, 4095, 20e-6, 0.066);
  camera->features[Dc1394Feature::kGain] = absoluteFeature(0, 680, 0.0, 24.0);
  return camera;
}

std::shared_ptr<FakeCamera> rawCamera(uint64_t guid, uint8_t pixel) {
  auto camera = std::make_shared<FakeCamera>();
  camera->guid = guid;
  camera->pixel = pixel;
  camera->features[Dc1394Feature::kShutter] = rawFeature(1, 1001);
  camera->features[Dc1394Feature::kGain] = rawFeature(16, 64);
  return camera;
}

class FakeDevice : public Dc1394Device {
 public:
  explicit FakeDevice(std::shared_ptr<FakeCamera> camera) : camera_(std::move(camera)) {
    camera_->open = true;
    ++camera_->times_opened;
  }
  ~FakeDevice() override { camera_->open = false; }

  uint64_t guid() const override { return camera_->guid; }
  std::string model() const override { return "Fake IIDC"; }
  Dc1394Result setIsoSpeed(int mbps) override {
    return camera_->call("dc1394_video_set_iso_speed", "iso " + std::to_string(mbps));
  }
  Dc1394Result setVideoMode(const std::string& mode) override {
    return camera_->call("dc1394_video_set_mode", "mode " + mode);
  }
  Dc1394Result setFrameRate(const std::string&, double hz) override {
    return camera_->call("dc1394_video_set_framerate", "rate " + std::to_string(hz));
  }
  Dc1394Result setFormat7(const std::string& mode, const Dc1394Roi& roi,
                          const std::string& coding) override {
    return camera_->call("dc1394_format7_set_roi",
                         "format7 " + mode + " " + std::to_string(roi.left) + "," +
                             std::to_string(roi.top) + " " + std::to_string(roi.width) + "x" +
                             std::to_string(roi.height) + " " + coding);
  }
  Dc1394Result featureInfo(Dc1394Feature feature, Dc1394FeatureInfo* info) override {
    const auto result = camera_->call("dc1394_feature_get", "");
    camera_->calls.pop_back();
    const auto found = camera_->features.find(feature);
    *info = found == camera_->features.end() ? Dc1394FeatureInfo() : found->second;
    return result;
  }
  Dc1394Result setFeatureMode(Dc1394Feature feature, bool manual) override {
    const auto result =
        camera_->call("dc1394_feature_set_mode",
                      std::string(dc1394FeatureName(feature)) + (manual ? " manual" : " auto"));
    if (result.ok()) camera_->manual[feature] = manual;
    return result;
  }
  Dc1394Result setAbsoluteControl(Dc1394Feature feature, bool on) override {
    camera_->absolute_control[feature] = on;
    return camera_->call("dc1394_feature_set_absolute_control", "");
  }
  Dc1394Result setAbsoluteValue(Dc1394Feature feature, double value) override {
    camera_->absolute_value[feature] = value;
    return camera_->call("dc1394_feature_set_absolute_value", "");
  }
  Dc1394Result setRawValue(Dc1394Feature feature, uint32_t value) override {
    camera_->raw_value[feature] = value;
    return camera_->call("dc1394_feature_set_value", "");
  }
  Dc1394Result startCapture(int dma_buffers) override {
    return camera_->call("dc1394_capture_setup", "capture " + std::to_string(dma_buffers));
  }
  Dc1394Result capture(bool deinterlace_stereo, Dc1394Image* image) override {
    if (camera_->capture_failures > 0) {
      --camera_->capture_failures;
      return Dc1394Result::failure("dc1394_capture_dequeue", "Generic failure");
    }
    image->stamp_s = camera_->clock != nullptr ? *camera_->clock : 0.0;
    if (deinterlace_stereo) {  // the first bytes stacked above the second ones
      image->image = cv::Mat(2 * camera_->height, camera_->width, CV_8UC1, cv::Scalar(0));
      image->image.rowRange(0, camera_->height).setTo(camera_->pixel);
      image->image.rowRange(camera_->height, 2 * camera_->height).setTo(camera_->pixel + 1);
    } else if (camera_->image_type == CV_16UC1) {
      image->image = cv::Mat(camera_->height, camera_->width, CV_16UC1,
                             cv::Scalar(camera_->pixel * 256 + 255));
    } else {
      image->image = cv::Mat(camera_->height, camera_->width, CV_8UC1, cv::Scalar(camera_->pixel));
    }
    return Dc1394Result::success();
  }

 private:
  std::shared_ptr<FakeCamera> camera_;
};

class FakeBus : public Dc1394Bus {
 public:
  struct State {
    std::vector<std::shared_ptr<FakeCamera>> cameras;
    bool cannot_start = false;
    int enumerations = 0;
    bool open = false;
  };
  explicit FakeBus(std::shared_ptr<State> state) : state_(std::move(state)) {}

  Dc1394Result open() override {
    if (state_->cannot_start) {
      return Dc1394Result::failure("dc1394_new", "libdc1394 found no FireWire platform");
    }
    state_->open = true;
    return Dc1394Result::success();
  }
  void close() override { state_->open = false; }
  std::string name() const override { return "FireWire bus (/dev/fw-fake)"; }
  Dc1394Result enumerate(std::vector<uint64_t>* guids) override {
    ++state_->enumerations;
    guids->clear();
    for (const auto& camera : state_->cameras) guids->push_back(camera->guid);
    return Dc1394Result::success();
  }
  Dc1394Result openCamera(uint64_t guid, std::unique_ptr<Dc1394Device>* device) override {
    for (const auto& camera : state_->cameras) {
      if (camera->guid == guid) {
        *device = std::make_unique<FakeDevice>(camera);
        return Dc1394Result::success();
      }
    }
    return Dc1394Result::failure("dc1394_camera_new", "no such camera");
  }

 private:
  std::shared_ptr<State> state_;
};

class Dc1394StereoCameraTest : public ::testing::Test {
 protected:
  Dc1394StereoCameraTest() : bus_(std::make_shared<FakeBus::State>()) {
    options_.left_guid = formatDc1394Guid(kLeft);
    options_.right_guid = formatDc1394Guid(kRight);
  }

  std::shared_ptr<FakeCamera> add(std::shared_ptr<FakeCamera> camera) {
    camera->clock = &now_;
    bus_->cameras.push_back(camera);
    return camera;
  }

  std::unique_ptr<Dc1394StereoCamera> make() {
    return std::make_unique<Dc1394StereoCamera>(
        options_, std::make_unique<FakeBus>(bus_), [this] { return now_; },
        [this](double s) {
          slept_ += s;
          now_ += s;
        });
  }

  static bool has(const FakeCamera& camera, const std::string& call) {
    return std::find(camera.calls.begin(), camera.calls.end(), call) != camera.calls.end();
  }

  Dc1394Options options_;
  std::shared_ptr<FakeBus::State> bus_;
  double now_ = 1000.0;
  double slept_ = 0.0;
  StereoFrame frame_;
  std::string error_;
};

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
  add(absoluteCamera(kStereo, 50));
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
    EXPECT_EQ(cv::mean(frame_.left)[0], 50.0);  // first bytes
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
  EXPECT_TRUE(has(*left, "rate 25.000000"));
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

TEST_F(Dc1394StereoCameraTest, TrueExposureIsTheCommandOlderThanTheResponseDelay) {
  add(absoluteCamera(kLeft, 10));
  add(absoluteCamera(kRight, 20));
  options_.response_delay_s = 0.1;
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_FALSE(frame_.true_exposure);  // nothing commanded yet: unknown
  camera->commandExposure({0.001, 0.0});
  now_ += 0.5;
  camera->commandExposure({0.002, 0.0});
  now_ += 0.05;  // the second command is younger than the delay
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(frame_.true_exposure);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, 0.001);
  now_ += 0.06;
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  ASSERT_TRUE(frame_.true_exposure);
  EXPECT_DOUBLE_EQ(frame_.true_exposure->shutter_s, 0.002);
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
  left->image_type = right->image_type = CV_16UC1;
  options_.video_mode = "640x480_mono16";
  auto camera = make();
  ASSERT_TRUE(camera->grab(&frame_, &error_)) << error_;
  EXPECT_EQ(frame_.left.type(), CV_8UC1);
  EXPECT_NEAR(cv::mean(frame_.left)[0], 11.0, 1.0);  // (10 * 256 + 255) / 256
  EXPECT_NEAR(cv::mean(frame_.right)[0], 21.0, 1.0);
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

TEST_F(Dc1394StereoCameraTest, InvalidOptionsAreRejectedAtConstruction) {
  options_.left_guid = "not-a-guid";
  EXPECT_THROW(make(), std::invalid_argument);
}

}  // namespace
}  // namespace camera
}  // namespace hdr_stereo
