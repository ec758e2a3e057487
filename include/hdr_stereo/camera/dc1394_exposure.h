#pragma once

// The exposure features of one IIDC camera (camera1394's features.cpp job, for
// the three features the method drives): SHUTTER and GAIN in manual mode (IRIS
// too where fitted, so that nothing but our commands changes the exposure),
// absolute control (s, dB) where the camera has it, else raw register values
// through a configured linear map, always clamped to what the device reports;
// after every write the value the camera holds is read back, and that is the
// exposure frames are recorded with.

#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_frame.h"
#include "hdr_stereo/camera/dc1394_options.h"
#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo::camera {

// How one feature of one camera is commanded.
struct Dc1394FeatureControl {
  Dc1394Feature feature = Dc1394Feature::kShutter;
  bool absolute = false;  // commands in units; else raw register values
  bool auto_capable = false;
  uint32_t raw_min = 0;  // device's register range
  uint32_t raw_max = 0;
  double unit_min = 0.0;  // range in units: the device's absolute range, or
  double unit_max = 0.0;  // the configured span of the raw range

  double clamp(double units) const;
  // Raw register value for a setting in units (linear map, rounded, clamped).
  uint32_t toRaw(double units) const;
  double fromRaw(uint32_t raw) const;
  // One register step in units: how far a read-back may be from a write.
  double step() const;
};

struct Dc1394ExposureFeatures {
  Dc1394FeatureControl shutter;
  Dc1394FeatureControl gain;
  bool iris_fitted = false;
};

// Queries SHUTTER, GAIN and IRIS, puts them in manual mode and selects absolute
// or raw control. frame_period_s spans the raw shutter range when
// options.raw_shutter_max_s is 0. False with `error` naming feature and call.
bool setUpDc1394Exposure(Dc1394Device& device, const Dc1394Options& options, double frame_period_s,
                         Dc1394ExposureFeatures* features, std::string* error);

// Writes an exposure (already within range) to the camera and reads back what
// it holds: `applied` is that, in units. A camera that kept another value than
// the one written (more than a register step off: a write libdc1394 reported
// as done) is not an error, but `mismatch` says so; else it is left empty.
// `raw`, where not null, gets the register values the camera holds (read back
// for absolute control too; unset when it cannot say). `written`, where set,
// is called once each feature is written and read back (SHUTTER, then GAIN):
// each write takes bus time, and a frame may come in between.
bool applyDc1394Exposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                         const Exposure& exposure, Exposure* applied, std::string* mismatch,
                         std::string* error, std::optional<Dc1394RawExposure>* raw = nullptr,
                         const std::function<void(Dc1394Feature)>& written = {});

// What SHUTTER and GAIN hold now, in units.
bool readDc1394Exposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                        Exposure* exposure, std::string* error,
                        std::optional<Dc1394RawExposure>* raw = nullptr);

// SHUTTER and GAIN in the camera's auto mode; refused, with nothing changed,
// when either has no auto mode.
bool setDc1394AutoExposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                           std::string* error);

// Which exposure each frame was taken with. A command counts from the frame it
// followed, in frames of that frame's stamps (the clock the scheduler counts
// on), with its own delay for SHUTTER and for GAIN; where the frame carries
// the registers it was taken with (Point Grey's embedded image information),
// the command that set them decides instead of the count.
class Dc1394ExposureHistory {
 public:
  Dc1394ExposureHistory(int shutter_delay_frames, int gain_delay_frames)
      : shutter_delay_(shutter_delay_frames), gain_delay_(gain_delay_frames) {}
  void clear() { entries_.clear(); }
  void setDelays(int shutter_delay_frames, int gain_delay_frames) {
    shutter_delay_ = shutter_delay_frames;
    gain_delay_ = gain_delay_frames;
  }
  // In force for every frame from now on (set before capture started).
  void start(const Exposure& exposure, const std::optional<Dc1394RawExposure>& raw = {});
  // Applied after the frame stamped after_stamp_s.
  void command(double after_stamp_s, const Exposure& applied,
               const std::optional<Dc1394RawExposure>& raw = {}) {
    command(after_stamp_s, after_stamp_s, applied, raw);
  }
  // SHUTTER written after the frame stamped after_shutter_s, GAIN after the
  // one stamped after_gain_s.
  void command(double after_shutter_s, double after_gain_s, const Exposure& applied,
               const std::optional<Dc1394RawExposure>& raw = {});
  // The exposure of the frame stamped stamp_s; nullopt when not known.
  std::optional<Exposure> at(double stamp_s, double frame_period_s,
                             const std::optional<Dc1394RawExposure>& embedded = {});

  // Commands kept: enough for any delay the options allow, twice over.
  static constexpr size_t kKept = 64;

 private:
  struct Entry {
    double after_shutter_s;
    double after_gain_s;
    Exposure exposure;
    std::optional<Dc1394RawExposure> raw;
  };
  int shutter_delay_;
  int gain_delay_;
  std::deque<Entry> entries_;
};

// The range every camera of the pair can do (the intersection), in units and raw.
ExposureRange dc1394ExposureRange(const std::vector<Dc1394ExposureFeatures>& cameras);

// The range assumed before any camera is open: the configured raw-map span.
ExposureRange configuredDc1394ExposureRange(const Dc1394Options& options, double frame_period_s);

Exposure clampExposure(const Exposure& exposure, const ExposureRange& range);

}  // namespace hdr_stereo::camera
