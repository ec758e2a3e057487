#pragma once

// The fixture of the dc1394 backend's tests on the fake bus
// (fake_dc1394_bus.h): two cameras by GUID, an injected clock that the fake
// cameras live in too, and a helper to look for a call a camera received.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>

#include "fake_dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_stereo_camera.h"

namespace hdr_stereo::camera {

constexpr uint64_t kLeft = 0x00b09d0100a1b2c3ULL;
constexpr uint64_t kRight = 0x00b09d0100a1b2c4ULL;
constexpr uint64_t kStereo = 0x00b09d0100c0ffeeULL;
constexpr uint64_t kOther = 0x0814436102000123ULL;

using fake::absoluteCamera;
using fake::absoluteFeature;
using fake::FakeBus;
using fake::FakeCamera;
using fake::rawCamera;
using fake::rawFeature;

class Dc1394StereoCameraTest : public ::testing::Test {
 protected:
  Dc1394StereoCameraTest() : bus_(std::make_shared<FakeBus::State>()) {
    options_.left_guid = formatDc1394Guid(kLeft);
    options_.right_guid = formatDc1394Guid(kRight);
    options_.measure_response_delay = false;  // its own test; the others count frames exactly
    clock_.now = [this] { return now_; };
    clock_.sleep = [this](double s) {
      slept_ += s;
      now_ += s;
    };
    bus_->clock = &clock_;
  }

  std::shared_ptr<FakeCamera> add(std::shared_ptr<FakeCamera> camera) {
    camera->clock = &clock_;
    bus_->cameras.push_back(camera);
    return camera;
  }

  std::unique_ptr<Dc1394StereoCamera> make() {
    return std::make_unique<Dc1394StereoCamera>(options_, std::make_unique<FakeBus>(bus_),
                                                clock_.now, clock_.sleep);
  }

  static bool has(const FakeCamera& camera, const std::string& call) {
    return std::find(camera.calls.begin(), camera.calls.end(), call) != camera.calls.end();
  }

  Dc1394Options options_;
  std::shared_ptr<FakeBus::State> bus_;
  fake::FakeClock clock_;
  double now_ = 1000.0;
  double slept_ = 0.0;
  StereoFrame frame_;
  std::string error_;
};

}  // namespace hdr_stereo::camera
