#include "hdr_stereo/camera/dc1394_frame_period.h"

#include <algorithm>
#include <vector>

namespace hdr_stereo::camera {

void Dc1394FramePeriod::add(double stamp_s, bool fresh) {
  if (!fresh) {
    last_.reset();
    return;
  }
  if (last_ && stamp_s > *last_) {
    intervals_.push_back(stamp_s - *last_);
    while (intervals_.size() > kIntervals) intervals_.pop_front();
  }
  last_ = stamp_s;
}

std::optional<double> Dc1394FramePeriod::period() const {
  if (intervals_.size() < kIntervals) return std::nullopt;
  std::vector<double> sorted(intervals_.begin(), intervals_.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  return sorted[sorted.size() / 2];
}

}  // namespace hdr_stereo::camera
