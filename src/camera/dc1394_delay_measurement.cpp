#include "hdr_stereo/camera/dc1394_delay_measurement.h"

#include <algorithm>
#include <cmath>

namespace hdr_stereo {
namespace camera {

Dc1394DelayMeasurement::Dc1394DelayMeasurement(const Exposure& base, const ExposureRange& range,
                                               int max_delay_frames)
    : base_(base), max_delay_(std::max(1, max_delay_frames)) {
  // A factor of two in exposure either way: up where there is room, else down.
  shutter_step_ = base_;
  shutter_step_.shutter_s =
      base_.shutter_s * 2.0 <= range.shutter_max_s ? base_.shutter_s * 2.0 : base_.shutter_s / 2.0;
  gain_step_ = base_;
  const double six_db = 20.0 * std::log10(2.0);
  gain_step_.gain_db =
      base_.gain_db + six_db <= range.gain_max_db ? base_.gain_db + six_db : base_.gain_db - six_db;
}

std::optional<int> Dc1394DelayMeasurement::measure(const char* feature) {
  const double after = after_.back();
  if (std::abs(after - before_) < kLeastLevelStep) {
    note_ += std::string(note_.empty() ? "" : "; ") + feature + ": the level moved only " +
             std::to_string(static_cast<int>(std::lround(std::abs(after - before_)))) +
             " grey levels (scene too dark or too bright), keeping the configured delay";
    return std::nullopt;
  }
  const double half = 0.5 * (before_ + after);
  for (size_t n = 0; n < after_.size(); ++n) {
    if ((after > before_) == (after_[n] > half)) {
      const int frames = static_cast<int>(n) + 1;  // frame 1 is the one after the step's
      note_ += std::string(note_.empty() ? "" : "; ") + feature + " " + std::to_string(frames) +
               " frames";
      return frames;
    }
  }
  return std::nullopt;
}

std::optional<Exposure> Dc1394DelayMeasurement::onFrame(double mean_level) {
  ++frames_;
  switch (phase_) {
    case Phase::kHoldShutterBase:
    case Phase::kHoldGainBase:
      if (frames_ < max_delay_ + 2) return std::nullopt;  // the base surely in force
      before_ = mean_level;
      after_.clear();
      frames_ = 0;
      if (phase_ == Phase::kHoldShutterBase) {
        phase_ = Phase::kShutterStep;
        return shutter_step_;
      }
      phase_ = Phase::kGainStep;
      return gain_step_;
    case Phase::kShutterStep:
    case Phase::kGainStep:
      after_.push_back(mean_level);
      if (frames_ < max_delay_ + 2) return std::nullopt;
      frames_ = 0;
      if (phase_ == Phase::kShutterStep) {
        shutter_delay_ = measure("SHUTTER");
        phase_ = Phase::kHoldGainBase;
        return base_;
      }
      gain_delay_ = measure("GAIN");
      phase_ = Phase::kDone;
      return base_;
    case Phase::kDone:
      break;
  }
  return std::nullopt;
}

}  // namespace camera
}  // namespace hdr_stereo
