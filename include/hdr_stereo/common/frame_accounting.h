#pragma once

// Which of a run's frames went all the way through the pipeline: published by
// the camera, matched by the stereo node, integrated into the map. Frames are
// named by their stamp [s], the one key all three stages share. A frame the
// camera published that was never matched, or matched but never integrated, is
// a dropped frame: counting them is how a run says honestly whether the
// pipeline kept up.

#include <cstdint>
#include <set>

namespace hdr_stereo {

struct FrameCounts {
  uint64_t published = 0;   // frames the camera published
  uint64_t matched = 0;     // of those, matched by the stereo node
  uint64_t integrated = 0;  // of those, integrated into the map
  uint64_t dropped() const { return published - integrated; }
  uint64_t droppedByStereo() const { return published - matched; }
  uint64_t droppedByMapper() const { return matched - integrated; }
};

class FrameAccounting {
 public:
  void onPublished(double stamp_s) { published_.insert(stamp_s); }
  // A stage's output implies its input was published, even if the camera's
  // own announcement of the frame was missed.
  void onMatched(double stamp_s);
  void onIntegrated(double stamp_s);

  // The frames stamped at or before end_s.
  FrameCounts countsUpTo(double end_s) const;

  // True once every stage has reported a frame stamped after end_s: each stage
  // works in stamp order, so nothing up to end_s is still on its way.
  bool drainedPast(double end_s) const;

 private:
  std::set<double> published_, matched_, integrated_;
};

}  // namespace hdr_stereo
