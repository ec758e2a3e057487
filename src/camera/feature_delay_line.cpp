#include "hdr_stereo/camera/feature_delay_line.h"

#include <cstdlib>

namespace hdr_stereo::camera {

void FeatureDelayLine::setDelays(int shutter_delay_frames, int gain_delay_frames) {
  lead_ = shutter_delay_frames - gain_delay_frames;
}

std::optional<Exposure> FeatureDelayLine::onFrame(const std::optional<Exposure>& command) {
  if (command) latest_ = command;
  if (!latest_) return std::nullopt;
  const size_t keep = static_cast<size_t>(std::abs(lead_)) + 1;
  past_.push_back(*latest_);
  while (past_.size() > keep) past_.pop_front();
  // The held-back feature takes the command `lead` frames old (the oldest
  // kept, until that many frames have passed).
  Exposure wanted = *latest_;
  if (lead_ > 0) wanted.gain_db = past_.front().gain_db;
  if (lead_ < 0) wanted.shutter_s = past_.front().shutter_s;
  if (written_ && written_->shutter_s == wanted.shutter_s && written_->gain_db == wanted.gain_db) {
    return std::nullopt;
  }
  written_ = wanted;
  return wanted;
}

}  // namespace hdr_stereo::camera
