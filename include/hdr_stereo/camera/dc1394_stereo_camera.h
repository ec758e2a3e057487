#pragma once

// StereoCamera backend for IIDC cameras through libdc1394: a stereo pair as two
// cameras by GUID or as one interleaved stereo device. Opening, camera state,
// exposure features, capture and frame decoding each live in their own file
// (dc1394_open, dc1394_camera_state, dc1394_exposure, dc1394_capture,
// dc1394_frame); this class is the driver that holds them together, and
// libdc1394 itself sits behind the Dc1394Bus seam.
//
// An absent bus or camera is not fatal: grab() tries to open at most once per
// retry_period_s and returns false with an error naming the bus, the GUIDs looked
// for and the libdc1394 call. No wait is unbounded: a frame not there within
// dc1394CaptureTimeout() is a failed capture, and after max_consecutive_failures
// failed captures the device is closed and reopened the same way (the policy
// is CaptureRecovery's, shared with the simulator's injected faults).
//
// Not thread-safe: call grab() and commandExposure() from one thread (the node's
// capture loop), as the StereoCamera interface's users do.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdr_stereo/camera/capture_recovery.h"
#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_capture.h"
#include "hdr_stereo/camera/dc1394_delay_measurement.h"
#include "hdr_stereo/camera/dc1394_exposure.h"
#include "hdr_stereo/camera/dc1394_frame_period.h"
#include "hdr_stereo/camera/dc1394_open.h"
#include "hdr_stereo/camera/dc1394_options.h"
#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo::camera {

class Dc1394StereoCamera : public StereoCamera {
 public:
  using Clock = std::function<double()>;      // wall-clock time [s]
  using Sleep = std::function<void(double)>;  // waits this long [s]

  // Throws std::invalid_argument with Dc1394Options::validate()'s text.
  Dc1394StereoCamera(const Dc1394Options& options, std::unique_ptr<Dc1394Bus> bus, Clock clock,
                     Sleep sleep);
  ~Dc1394StereoCamera() override;

  // What the backend has seen, for diagnostics.
  struct Status {
    int reopens = 0;                 // closed after max_consecutive_failures and reopened
    std::string last_reopen_cause;   // the failure that closed it
    uint64_t frames_dropped = 0;     // dropped to bring the eyes into step
    double frame_rate_hz = 0.0;      // what the cameras report running at (0: not read)
    std::string frame_rate_note;     // set when that is not the rate asked for
    double measured_period_s = 0.0;  // from the frames' stamps (0: not yet)
    std::string format7_packets;     // Format7: packet size and bandwidth booked
    double eye_offset_s = 0.0;       // right stamp - left stamp of the last pair
    int frames_behind = 0;           // newer frames already in the ring at the last grab
    uint64_t corrupt_frames = 0;     // frames whose embedded counter disagreed with their stamp
    std::string last_corrupt_frame;
    uint64_t exposure_mismatches = 0;  // writes the camera did not take
    std::string last_exposure_mismatch;
    std::string auto_exposure_error;  // why the camera's auto exposure was refused
    int shutter_delay_frames = 0;     // in use: measured, else configured (the later eye's)
    int gain_delay_frames = 0;
    std::string delay_measurement;   // what the measurement found, or why not
    bool delays_measured = false;    // both delays in use are the measurement's
    bool embedded_exposure = false;  // frames carry SHUTTER and GAIN (Point Grey)
    bool little_endian = false;      // 16-bit pixels arrive low byte first
    std::string bayer;               // colour filter demosaiced ("" grey)
  };

  StereoCameraModel model() const override;
  ExposureRange exposureRange() const override;
  double framePeriod() const override;
  void commandExposure(const Exposure& exposure) override;
  bool grab(StereoFrame* frame, std::string* error) override;

  // The camera's own auto exposure (SHUTTER and GAIN in auto mode), for the
  // node's auto mode; commandExposure() puts them back in manual. Refused, with
  // the cameras left open and in manual, when one has no auto mode.
  bool setCameraAutoExposure(std::string* error);

  // Whether the camera's own auto exposure is on, or asked for while closed
  // (false again once a camera refused it).
  bool cameraAutoExposure() const { return camera_auto_; }
  const Status& status() const { return status_; }
  const CaptureRecovery* recovery() const override { return &*recovery_; }
  // The timeout of one frame's capture [s].
  double captureTimeout() const;

  bool isOpen() const { return !cameras_.empty(); }
  // Whether the open cameras take absolute (s, dB) exposure commands.
  bool absoluteExposure() const { return absolute_; }
  // The exposure last applied, after clamping to the device's range, as the
  // left camera (0) or the right one (1) read it back.
  const Exposure& appliedExposure(size_t camera = 0) const { return eyes_.at(camera).applied; }

 private:
  bool tryOpen(std::string* error);
  void closeCameras();
  bool applyCommand(std::string* error);
  bool applyExposure(const Exposure& exposure, std::string* error);
  bool measureDelay(const std::vector<Dc1394Image>& images, const cv::Mat& left,
                    const cv::Mat& right, std::string* error);
  bool checkFrameCounters(const std::vector<Dc1394Image>& images, std::string* failure);
  // The stamp of the newest frame camera i took before now (the one a write
  // now follows), from its last delivered frame and the period.
  std::optional<double> followedStamp(size_t camera) const;
  // How long a frame takes to come over the bus after its stamp (its first packet) [s].
  double transferTime() const;
  bool switchToCameraAuto(std::string* error);
  bool captureFrame(StereoFrame* frame, std::string* error);
  bool decode(const std::vector<Dc1394Image>& images, cv::Mat* left, cv::Mat* right,
              std::string* error) const;
  std::string describe(size_t camera) const;

  Dc1394Options options_;
  std::unique_ptr<Dc1394Bus> bus_;
  Clock clock_;
  Sleep sleep_;

  std::vector<Dc1394OpenCamera> cameras_;         // left, right; or one interleaved
  std::vector<Dc1394ExposureFeatures> features_;  // one per camera
  ExposureRange range_;
  double frame_period_s_ = 0.0;  // asked for; what the cameras report once open
  bool absolute_ = false;
  bool camera_auto_ = false;
  std::optional<Exposure> wanted_;  // last command, re-applied after a reopen
  // What each camera holds and has been told, one per camera (index 0 is
  // the left eye, or the interleaved head).
  struct Eye {
    Exposure applied;                                   // read back after the last write
    std::optional<Dc1394RawExposure> raw;               // its register values
    Dc1394ExposureHistory history{0, 0};                // which exposure each frame had
    std::optional<double> last_stamp_s;                 // of its last frame delivered
    std::optional<uint32_t> last_counter;               // embedded frame counter of that frame
    std::optional<Dc1394DelayMeasurement> measurement;  // on the first opening
  };
  std::vector<Eye> eyes_{1};
  // Per camera: SHUTTER and GAIN delays in use (configured, else measured).
  std::vector<std::pair<int, int>> delays_;
  std::string command_error_;  // a failed command, reported by the next grab
  bool measuring_ = false;     // the delay measurement runs
  bool delay_measured_ = false;
  Dc1394FramePeriod measured_period_;        // of the left camera's frames
  std::optional<CaptureRecovery> recovery_;  // made once the options are checked
  uint64_t sequence_ = 0;
  int width_ = 0;
  int height_ = 0;
  Status status_;
};

// The backend on the real FireWire bus, with the system clock.
// Throws std::invalid_argument when the options are invalid.
std::unique_ptr<StereoCamera> makeDc1394StereoCamera(const Dc1394Options& options);

}  // namespace hdr_stereo::camera
