#pragma once

// Measuring the camera's response delay on opening, in frames, one count for
// SHUTTER and one for GAIN (many sensors take them on different frames): hold
// an exposure until it is surely in force, step the shutter, count the frames
// until the mean level moves past half its step; back, then the same with
// the gain. Counted from the frame the step followed, as the frame's exposure
// is (Dc1394ExposureHistory). A scene too dark or too bright for the level to
// move leaves the configured delays.

#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo {
namespace camera {

class Dc1394DelayMeasurement {
 public:
  // base: where to step from; range: what may be commanded; max_delay_frames:
  // how long a step may take to show (also how long each exposure is held).
  Dc1394DelayMeasurement(const Exposure& base, const ExposureRange& range, int max_delay_frames);

  // The exposure held now (command it before the first frame).
  const Exposure& start() const { return base_; }
  // One frame's mean grey level [0..255]; the exposure to command after it, if any.
  std::optional<Exposure> onFrame(double mean_level);

  bool done() const { return phase_ == Phase::kDone; }
  std::optional<int> shutterDelayFrames() const { return shutter_delay_; }
  std::optional<int> gainDelayFrames() const { return gain_delay_; }
  // What was measured, or why not.
  const std::string& note() const { return note_; }

  // The level must move at least this much for a step to count [grey levels].
  static constexpr double kLeastLevelStep = 8.0;

 private:
  enum class Phase { kHoldShutterBase, kShutterStep, kHoldGainBase, kGainStep, kDone };
  std::optional<int> measure(const char* feature);

  Exposure base_;
  Exposure shutter_step_;
  Exposure gain_step_;
  int max_delay_;
  Phase phase_ = Phase::kHoldShutterBase;
  int frames_ = 0;             // in the present phase
  double before_ = 0.0;        // level before the step
  std::vector<double> after_;  // levels of the frames after the step
  std::optional<int> shutter_delay_;
  std::optional<int> gain_delay_;
  std::string note_;
};

}  // namespace camera
}  // namespace hdr_stereo
