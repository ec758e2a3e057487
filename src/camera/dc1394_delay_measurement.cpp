#include "hdr_stereo/camera/dc1394_delay_measurement.h"

#include <algorithm>
#include <cmath>

namespace hdr_stereo::camera {

Dc1394DelayMeasurement::Dc1394DelayMeasurement(const Exposure& base, const ExposureRange& range,
                                               int max_delay_frames, size_t eyes)
    : base_(base), max_delay_(std::max(1, max_delay_frames)), eyes_(std::max<size_t>(1, eyes)) {
  // A factor of two in exposure either way: up where there is room, else down.
  shutter_step_ = base_;
  shutter_step_.shutter_s =
      base_.shutter_s * 2.0 <= range.shutter_max_s ? base_.shutter_s * 2.0 : base_.shutter_s / 2.0;
  gain_step_ = base_;
  const double six_db = 20.0 * std::log10(2.0);
  gain_step_.gain_db =
      base_.gain_db + six_db <= range.gain_max_db ? base_.gain_db + six_db : base_.gain_db - six_db;
}

std::optional<int> Dc1394DelayMeasurement::measure(size_t index, const char* feature) {
  Eye& eye = eyes_[index];
  const std::string who = eyes_.size() == 1
                              ? std::string(feature)
                              : std::string(index == 0 ? "left " : "right ") + feature;
  if (eye.after.empty()) {
    note_ += std::string(note_.empty() ? "" : "; ") + who + ": no frame after the step";
    return std::nullopt;
  }
  const double after = eye.after.back().second;
  if (std::abs(after - eye.before) < kLeastLevelStep) {
    note_ += std::string(note_.empty() ? "" : "; ") + who + ": the level moved only " +
             std::to_string(static_cast<int>(std::lround(std::abs(after - eye.before)))) +
             " grey levels (scene too dark or too bright), keeping the configured delay";
    return std::nullopt;
  }
  const double half = 0.5 * (eye.before + after);
  for (const auto& [count, level] : eye.after) {
    if ((after > eye.before) == (level > half)) {
      const int frames = static_cast<int>(count);  // frame 1 is the one after the step's
      note_ +=
          std::string(note_.empty() ? "" : "; ") + who + " " + std::to_string(frames) + " frames";
      return frames;
    }
  }
  return std::nullopt;
}

std::optional<Exposure> Dc1394DelayMeasurement::onFrame(const std::vector<double>& mean_levels,
                                                        const std::vector<double>& stamps_s,
                                                        double period_s) {
  const bool stepping = phase_ == Phase::kShutterStep || phase_ == Phase::kGainStep;
  // Frames since the one each eye's step followed, on its stamps.
  std::vector<long> counts(eyes_.size(), 0);
  for (size_t i = 0; i < eyes_.size() && i < mean_levels.size(); ++i) {
    const Eye& eye = eyes_[i];
    counts[i] = eye.followed ? std::lround((stamps_s.at(i) - *eye.followed) / period_s)
                             : static_cast<long>(eye.after.size()) + 1;
  }
  if (stepping && counts[0] < 1) return std::nullopt;  // taken before the step was written
  ++frames_;
  switch (phase_) {
    case Phase::kHoldShutterBase:
    case Phase::kHoldGainBase:
      if (frames_ < max_delay_ + 2) return std::nullopt;  // the base surely in force
      for (size_t i = 0; i < eyes_.size() && i < mean_levels.size(); ++i) {
        eyes_[i].before = mean_levels[i];
        eyes_[i].after.clear();
        eyes_[i].followed.reset();
      }
      frames_ = 0;
      if (phase_ == Phase::kHoldShutterBase) {
        phase_ = Phase::kShutterStep;
        return shutter_step_;
      }
      phase_ = Phase::kGainStep;
      return gain_step_;
    case Phase::kShutterStep:
    case Phase::kGainStep:
      for (size_t i = 0; i < eyes_.size() && i < mean_levels.size(); ++i) {
        if (counts[i] >= 1) eyes_[i].after.emplace_back(counts[i], mean_levels[i]);
      }
      if (frames_ < max_delay_ + 2) return std::nullopt;
      frames_ = 0;
      if (phase_ == Phase::kShutterStep) {
        for (size_t i = 0; i < eyes_.size(); ++i) eyes_[i].shutter = measure(i, "SHUTTER");
        phase_ = Phase::kHoldGainBase;
        return base_;
      }
      for (size_t i = 0; i < eyes_.size(); ++i) eyes_[i].gain = measure(i, "GAIN");
      phase_ = Phase::kDone;
      return base_;
    case Phase::kDone:
      break;
  }
  return std::nullopt;
}

}  // namespace hdr_stereo::camera
