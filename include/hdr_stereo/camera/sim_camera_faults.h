#pragma once

// Camera faults injected into the simulator backend, so that what camera_node
// does when a real camera misbehaves can be tested on the simulator: frames
// that never arrive, a stream that stalls, a camera that leaves the bus and
// comes back, exposure commands the camera does not take. The faulty camera
// wraps a SimStereoCamera and fails the way the dc1394 backend does (the same
// texts: "no frame within ..."), and it recovers through the same
// CaptureRecovery: after max_consecutive_failures failed grabs it is closed
// and reopened, an open failing (while disconnected) is retried every
// retry_period.
//
// Time is scene time: a failed grab lets the scene time pass that a real
// camera's would (the capture timeout for a stall, a frame period otherwise),
// and waits the matching wall time through `wall_sleep` (scaled by the node's
// rate factor), so stamps after a fault show the gap, as on hardware.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hdr_stereo/camera/capture_recovery.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"

namespace hdr_stereo::camera {

struct SimCameraFaults {
  // Frames (the simulator's frame numbers, 0 at scene time 0) never delivered.
  std::vector<uint64_t> drop_frames;
  double drop_probability = 0.0;  // every other frame lost with this probability [0, 0.9]
  uint64_t seed = 1;              // of the random drops and command failures
  // The stream stalls (grabs time out) for stall_duration_s from scene time
  // stall_at_s; < 0: never.
  double stall_at_s = -1.0;
  double stall_duration_s = 0.0;
  // The camera leaves the bus (captures and opens fail) for
  // disconnect_duration_s from scene time disconnect_at_s; < 0: never.
  double disconnect_at_s = -1.0;
  double disconnect_duration_s = 0.0;
  // Exposure commands the camera does not take (it keeps exposing at what it
  // had): the N-th command (1: the first; 0: none) and a random fraction.
  uint64_t fail_exposure_command = 0;
  double fail_exposure_fraction = 0.0;  // [0, 0.9]
  // The recovery's (CaptureRecovery), as the dc1394 backend's options.
  int max_consecutive_failures = 5;
  double retry_period_s = 1.0;

  // Empty if usable, else what is wrong, naming the field and its range.
  std::string validate() const;
};

class FaultySimStereoCamera : public StereoCamera {
 public:
  using Sleep = std::function<void(double)>;  // waits this long in wall time [s]

  // Throws std::invalid_argument with SimCameraFaults::validate()'s text.
  FaultySimStereoCamera(std::unique_ptr<SimStereoCamera> camera, const SimCameraFaults& faults,
                        Sleep wall_sleep);

  // The faults injected so far.
  struct Injected {
    uint64_t dropped_frames = 0;
    uint64_t stalled_grabs = 0;       // grabs that timed out in the stall
    uint64_t disconnected_grabs = 0;  // grabs and opens that failed while off the bus
    uint64_t failed_exposure_commands = 0;
  };

  StereoCameraModel model() const override { return camera_->model(); }
  ExposureRange exposureRange() const override { return camera_->exposureRange(); }
  double framePeriod() const override { return camera_->framePeriod(); }
  void commandExposure(const Exposure& exposure) override;
  bool grab(StereoFrame* frame, std::string* error) override;
  const CaptureRecovery* recovery() const override { return &recovery_; }

  const Injected& injected() const { return injected_; }
  const SimCameraFaults& faults() const { return faults_; }
  bool isOpen() const { return open_; }
  SimStereoCamera& simulator() { return *camera_; }
  // The longest a grab waits for a frame before it fails [s] (as the dc1394
  // backend's dc1394CaptureTimeout: two periods and the longest shutter).
  double captureTimeout() const;

 private:
  // `faults`, or std::invalid_argument with validate()'s text.
  static SimCameraFaults checked(const SimCameraFaults& faults);
  double now() const { return camera_->nextFrameTime(); }
  // Lets `seconds` of scene time pass without a frame.
  void pass(double seconds);
  bool stalled(double t) const;
  bool disconnected(double t) const;
  bool dropped(uint64_t sequence) const;

  std::unique_ptr<SimStereoCamera> camera_;
  SimCameraFaults faults_;
  Sleep wall_sleep_;
  CaptureRecovery recovery_;
  bool open_ = true;  // the simulator is there from the start
  uint64_t commands_ = 0;
  Injected injected_;
};

}  // namespace hdr_stereo::camera
