#include "hdr_stereo/camera/sim_camera_faults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/camera/dc1394_capture.h"
#include "hdr_stereo/common/parameter_range.h"

namespace hdr_stereo::camera {
namespace {

// A uniform number in [0, 1) from (seed, stream, index), the same whatever
// else happened before (splitmix64): a drop or a failed command does not
// depend on how many frames the node grabbed or commands it sent earlier.
double uniform(uint64_t seed, uint64_t stream, uint64_t index) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + stream * 0xbf58476d1ce4e5b9ULL + index;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

bool within(double t, double at, double duration) {
  return at >= 0.0 && t + 1e-9 >= at && t < at + duration - 1e-9;
}

std::string interval(const char* what, double at, double duration) {
  char text[96];
  std::snprintf(text, sizeof(text), "%s at %g s for %g s", what, at, duration);
  return text;
}

}  // namespace

SimCameraFaults FaultySimStereoCamera::checked(const SimCameraFaults& faults) {
  const std::string error = faults.validate();
  if (!error.empty()) throw std::invalid_argument("sim camera faults: " + error);
  return faults;
}

std::string SimCameraFaults::validate() const {
  using common::outsideRange;
  for (const std::string& error :
       {outsideRange("fault_drop_probability", drop_probability, 0.0, 0.9),
        outsideRange("fault_fail_exposure_fraction", fail_exposure_fraction, 0.0, 0.9),
        outsideRange("fault_stall_duration", stall_duration_s, 0.0, 600.0, "s"),
        outsideRange("fault_disconnect_duration", disconnect_duration_s, 0.0, 600.0, "s"),
        outsideRange("max_consecutive_failures", max_consecutive_failures, 1, 1000, "frames"),
        outsideRange("retry_period", retry_period_s, 0.1, 60.0, "s")}) {
    if (!error.empty()) return error;
  }
  if (!std::isfinite(stall_at_s) || !std::isfinite(disconnect_at_s)) {
    return "fault_stall_at and fault_disconnect_at must be finite (< 0: none)";
  }
  if (stall_at_s >= 0.0 && stall_duration_s <= 0.0) {
    return "fault_stall_at = " + std::to_string(stall_at_s) +
           " needs fault_stall_duration > 0 s (it is 0)";
  }
  if (disconnect_at_s >= 0.0 && disconnect_duration_s <= 0.0) {
    return "fault_disconnect_at = " + std::to_string(disconnect_at_s) +
           " needs fault_disconnect_duration > 0 s (it is 0)";
  }
  return "";
}

FaultySimStereoCamera::FaultySimStereoCamera(std::unique_ptr<SimStereoCamera> camera,
                                             const SimCameraFaults& faults, Sleep wall_sleep)
    : camera_(std::move(camera)),
      faults_(checked(faults)),
      wall_sleep_(std::move(wall_sleep)),
      recovery_(
          faults_.max_consecutive_failures, faults_.retry_period_s, [this] { return now(); },
          [this](double s) { pass(s); }) {
  if (!camera_ || !wall_sleep_) {
    throw std::invalid_argument("sim camera faults: needs a camera and a sleep function");
  }
  std::sort(faults_.drop_frames.begin(), faults_.drop_frames.end());
}

double FaultySimStereoCamera::captureTimeout() const {
  return dc1394CaptureTimeout(camera_->framePeriod(), camera_->exposureRange().shutter_max_s);
}

void FaultySimStereoCamera::pass(double seconds) {
  if (seconds <= 0.0) return;
  const double period = camera_->framePeriod();
  camera_->skipFrames(static_cast<uint64_t>(std::max(1.0, std::ceil(seconds / period - 1e-9))));
  wall_sleep_(seconds);
}

bool FaultySimStereoCamera::stalled(double t) const {
  return within(t, faults_.stall_at_s, faults_.stall_duration_s);
}

bool FaultySimStereoCamera::disconnected(double t) const {
  return within(t, faults_.disconnect_at_s, faults_.disconnect_duration_s);
}

bool FaultySimStereoCamera::dropped(uint64_t sequence) const {
  return std::binary_search(faults_.drop_frames.begin(), faults_.drop_frames.end(), sequence) ||
         (faults_.drop_probability > 0.0 &&
          uniform(faults_.seed, 1, sequence) < faults_.drop_probability);
}

void FaultySimStereoCamera::commandExposure(const Exposure& exposure) {
  const uint64_t n = ++commands_;
  if (n == faults_.fail_exposure_command ||
      (faults_.fail_exposure_fraction > 0.0 &&
       uniform(faults_.seed, 2, n) < faults_.fail_exposure_fraction)) {
    ++injected_.failed_exposure_commands;  // not taken: the camera keeps what it had
    return;
  }
  camera_->commandExposure(exposure);
}

bool FaultySimStereoCamera::grab(StereoFrame* frame, std::string* error) {
  if (!open_) {
    if (!recovery_.openDue(framePeriod(), error)) return false;
    const bool away = disconnected(now());
    if (away) ++injected_.disconnected_grabs;
    const std::string failure =
        away ? "sim camera not found on the bus (injected " +
                   interval("disconnect", faults_.disconnect_at_s, faults_.disconnect_duration_s) +
                   ")"
             : "";
    if (!recovery_.opened(!away, failure, error)) return false;
    open_ = true;
  }
  std::string failure;
  const double t = now();
  if (disconnected(t)) {
    ++injected_.disconnected_grabs;
    pass(framePeriod());
    failure = "sim camera: capture failed: the camera left the bus (injected " +
              interval("disconnect", faults_.disconnect_at_s, faults_.disconnect_duration_s) + ")";
  } else if (stalled(t)) {
    ++injected_.stalled_grabs;
    const double timeout = captureTimeout();
    pass(timeout);
    char text[160];
    std::snprintf(text, sizeof(text), "sim camera: no frame within %.1f ms (injected %s)",
                  timeout * 1e3,
                  interval("stall", faults_.stall_at_s, faults_.stall_duration_s).c_str());
    failure = text;
  }
  if (!failure.empty()) {
    if (recovery_.captureFailed(failure, error)) open_ = false;
    return false;
  }
  // A lost frame never arrives: the next one does (its number shows the gap).
  while (dropped(camera_->nextSequence())) {
    ++injected_.dropped_frames;
    camera_->skipFrames(1);
  }
  if (!camera_->grab(frame, error)) return false;
  recovery_.captureSucceeded();
  return true;
}

}  // namespace hdr_stereo::camera
