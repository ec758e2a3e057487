#pragma once

// The frame period the cameras really run at, measured from the stamps of
// consecutive frames: an external trigger sets it (not frame_rate), and a
// Format7 camera limited by its sensor runs slower than its packets would
// carry (the 8000 / packets-per-frame read-back overestimates it). The
// median of the last intervals between fresh frames (none newer waiting in
// the ring), so that a frame dropped now and then does not count, nor a
// consumer slower than the camera, whose ring loses every other frame.

#include <deque>
#include <optional>

namespace hdr_stereo::camera {

class Dc1394FramePeriod {
 public:
  // Intervals the estimate needs, and keeps.
  static constexpr size_t kIntervals = 8;

  void clear() {
    last_.reset();
    intervals_.clear();
  }
  // The stamp of the next frame one camera delivered [s], and whether it was
  // fresh; an interval counts between two fresh frames.
  void add(double stamp_s, bool fresh);
  // The median interval, once kIntervals are in [s].
  std::optional<double> period() const;

 private:
  std::optional<double> last_;
  std::deque<double> intervals_;
};

}  // namespace hdr_stereo::camera
