#pragma once

// StereoCamera backend for IIDC cameras through libdc1394: a stereo pair as two
// cameras by GUID or as one interleaved stereo device. Opening, exposure
// features and capture each live in their own file (dc1394_open, dc1394_exposure,
// this class); libdc1394 itself sits behind the Dc1394Bus seam.
//
// An absent bus or camera is not fatal: grab() tries to open at most once per
// retry_period_s and returns false with an error naming the bus, the GUIDs looked
// for and the libdc1394 call; after max_consecutive_failures failed captures the
// device is closed and reopened the same way.
//
// Not thread-safe: call grab() and commandExposure() from one thread (the node's
// capture loop), as the StereoCamera interface's users do.

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_exposure.h"
#include "hdr_stereo/camera/dc1394_open.h"
#include "hdr_stereo/camera/dc1394_options.h"
#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo {
namespace camera {

class Dc1394StereoCamera : public StereoCamera {
 public:
  using Clock = std::function<double()>;      // wall-clock time [s]
  using Sleep = std::function<void(double)>;  // waits this long [s]

  // Throws std::invalid_argument with Dc1394Options::validate()'s text.
  Dc1394StereoCamera(const Dc1394Options& options, std::unique_ptr<Dc1394Bus> bus, Clock clock,
                     Sleep sleep);
  ~Dc1394StereoCamera() override;

  StereoCameraModel model() const override;
  ExposureRange exposureRange() const override;
  double framePeriod() const override;
  void commandExposure(const Exposure& exposure) override;
  bool grab(StereoFrame* frame, std::string* error) override;

  // The camera's own auto exposure (SHUTTER and GAIN in auto mode), for the
  // node's auto mode; commandExposure() puts them back in manual.
  bool setCameraAutoExposure(std::string* error);

  bool isOpen() const { return !cameras_.empty(); }
  // Whether the open cameras take absolute (s, dB) exposure commands.
  bool absoluteExposure() const { return absolute_; }
  // The exposure last applied, after clamping to the device's range.
  const Exposure& appliedExposure() const { return applied_; }

 private:
  struct Command {
    double time_s;
    Exposure exposure;
  };

  bool tryOpen(std::string* error);
  void closeCameras();
  bool applyCommand(std::string* error);
  bool captureFrame(StereoFrame* frame, std::string* error);
  std::optional<Exposure> exposureAt(double stamp_s);

  Dc1394Options options_;
  std::unique_ptr<Dc1394Bus> bus_;
  Clock clock_;
  Sleep sleep_;

  std::vector<Dc1394OpenCamera> cameras_;         // left, right; or one interleaved
  std::vector<Dc1394ExposureFeatures> features_;  // one per camera
  ExposureRange range_;
  bool absolute_ = false;
  bool camera_auto_ = false;
  std::optional<Exposure> wanted_;  // last command, re-applied after a reopen
  Exposure applied_;
  std::string command_error_;     // a failed command, reported by the next grab
  std::deque<Command> commands_;  // applied exposures, for true_exposure
  bool attempted_open_ = false;
  double last_open_attempt_s_ = 0.0;
  std::string open_error_;
  int consecutive_failures_ = 0;
  uint64_t sequence_ = 0;
  int width_ = 0;
  int height_ = 0;
};

// The backend on the real FireWire bus, with the system clock.
// Throws std::invalid_argument when the options are invalid.
std::unique_ptr<StereoCamera> makeDc1394StereoCamera(const Dc1394Options& options);

}  // namespace camera
}  // namespace hdr_stereo
