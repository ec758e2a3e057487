#pragma once

// The seam between camera_node and a stereo camera. Two backends implement it:
// the simulator (sim, the default) and libdc1394 (IIDC cameras). The node
// commands exposure in absolute units; a backend clamps to what its device
// reports and says what it applied.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo::camera {
class CaptureRecovery;
}  // namespace hdr_stereo::camera

namespace hdr_stereo::camera {

// An exposure in the camera's absolute units.
struct Exposure {
  double shutter_s = 0.0;  // integration time [s]
  double gain_db = 0.0;    // analog gain [dB]
};

// What the sensor integrates, up to a constant: shutter x linear gain [s].
inline double linearExposure(const Exposure& exposure) {
  return exposure.shutter_s * std::pow(10.0, exposure.gain_db / 20.0);
}

// What the device can do: absolute limits and, for IIDC, the raw register range.
struct ExposureRange {
  double shutter_min_s = 0.0;
  double shutter_max_s = 0.0;
  double gain_min_db = 0.0;
  double gain_max_db = 0.0;
  uint32_t shutter_raw_min = 0;
  uint32_t shutter_raw_max = 0;
  uint32_t gain_raw_min = 0;
  uint32_t gain_raw_max = 0;
};

struct StereoFrame {
  cv::Mat left;           // CV_8UC1
  cv::Mat right;          // CV_8UC1, same size
  double stamp_s = 0.0;   // capture time: wall clock on hardware, scene time on the simulator
  uint64_t sequence = 0;  // frame counter of the backend
  // The exposure the frame was really taken with, where the backend knows it
  // (the simulator does; on hardware it is inferred from the command history).
  // The left eye's; the right eye's where the backend knows it on its own.
  std::optional<Exposure> true_exposure;
  // The right eye's exposure, where it can differ from the left's (two
  // cameras, written one after the other, each holding its own read-back
  // value and delay); unset when the backend does not tell the eyes apart.
  std::optional<Exposure> true_exposure_right;
  // Whether each eye's exposure is the camera's own report of this frame (the
  // simulator's state, the registers a dc1394 camera embeds in its frames)
  // rather than inferred from the commands and the delays (a dc1394 camera
  // without embedded frame info) or unknown (unset). The eyes are compared
  // only where both are reported; elsewhere their levels tell them apart
  // (exposure/eye_level_check.h).
  bool left_exposure_reported = true;
  bool right_exposure_reported = true;
  // The right eye's capture time minus the left's [s]; 0 where the eyes are
  // one exposure (a simulator, an interleaved stereo head).
  double eye_offset_s = 0.0;
  // Ground-truth pose of the left optical frame in the world (simulator only).
  std::optional<Eigen::Isometry3d> world_from_camera;
};

class StereoCamera {
 public:
  virtual ~StereoCamera() = default;

  // Rectified model of the pair (image size, intrinsics, baseline).
  virtual StereoCameraModel model() const = 0;
  virtual ExposureRange exposureRange() const = 0;
  // Nominal time between frames [s].
  virtual double framePeriod() const = 0;
  // Commands a new exposure; it takes effect after the camera's response delay.
  virtual void commandExposure(const Exposure& exposure) = 0;
  // The next frame. Hardware blocks until it arrives; the simulator renders it
  // and advances its clock by one frame period. False with `error` set on failure.
  virtual bool grab(StereoFrame* frame, std::string* error) = 0;
  // How the camera is reopened after failed captures (capture_recovery.h),
  // for diagnostics; null when it has no such thing (a fault-free simulator).
  virtual const CaptureRecovery* recovery() const { return nullptr; }
};

}  // namespace hdr_stereo::camera
