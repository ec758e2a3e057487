#pragma once

// Measuring the camera's response delay on opening, in frames, one count for
// SHUTTER and one for GAIN (many sensors take them on different frames): hold
// an exposure until it is surely in force, step the shutter, count the frames
// until the mean level moves past half its step; back, then the same with
// the gain. Counted on the frames' stamps from the frame the step followed
// (the newest one taken before the write, which may still be in the ring),
// as the frame's exposure is (Dc1394ExposureHistory), and for each eye on its
// own: two cameras are written one after the other and may differ. A scene
// too dark or too bright for the level to move leaves the configured delays.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo::camera {

class Dc1394DelayMeasurement {
 public:
  // base: where to step from; range: what may be commanded; max_delay_frames:
  // how long a step may take to show (also how long each exposure is held);
  // eyes: 1 (one camera) or 2 (left, right).
  Dc1394DelayMeasurement(const Exposure& base, const ExposureRange& range, int max_delay_frames,
                         size_t eyes = 1);

  // The exposure held now (command it before the first frame).
  const Exposure& start() const { return base_; }
  // One frame of each eye: mean grey level [0..255] and stamp [s], and the
  // frame period [s]; the exposure to command after it, if any (then say
  // when each eye was written with commanded()). Eye 0 paces the steps.
  std::optional<Exposure> onFrame(const std::vector<double>& mean_levels,
                                  const std::vector<double>& stamps_s, double period_s);
  // The last exposure returned was written to this eye's camera, SHUTTER
  // after its frame stamped after_shutter_s, GAIN after after_gain_s: frames
  // up to the stepped feature's are from before the step.
  void commanded(size_t eye, double after_shutter_s, double after_gain_s) {
    eyes_.at(eye).followed = phase_ == Phase::kGainStep ? after_gain_s : after_shutter_s;
  }

  bool done() const { return phase_ == Phase::kDone; }
  std::optional<int> shutterDelayFrames(size_t eye = 0) const { return eyes_.at(eye).shutter; }
  std::optional<int> gainDelayFrames(size_t eye = 0) const { return eyes_.at(eye).gain; }
  // What was measured, or why not.
  const std::string& note() const { return note_; }

  // The level must move at least this much for a step to count [grey levels].
  static constexpr double kLeastLevelStep = 8.0;

 private:
  enum class Phase { kHoldShutterBase, kShutterStep, kHoldGainBase, kGainStep, kDone };
  struct Eye {
    double before = 0.0;  // level before the step
    // Frames after the step: how many frames after the one it followed, level.
    std::vector<std::pair<long, double>> after;
    std::optional<double> followed;  // stamp of the frame the step followed
    std::optional<int> shutter;
    std::optional<int> gain;
  };
  std::optional<int> measure(size_t eye, const char* feature);

  Exposure base_;
  Exposure shutter_step_;
  Exposure gain_step_;
  int max_delay_;
  Phase phase_ = Phase::kHoldShutterBase;
  int frames_ = 0;  // of eye 0 in the present phase
  std::vector<Eye> eyes_;
  std::string note_;
};

}  // namespace hdr_stereo::camera
