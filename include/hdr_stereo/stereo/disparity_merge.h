#pragma once

// The paper's static merge: from K disparity images of one static scene (one
// exposure cycle, or any K frames), per pixel the disparity of the source with
// the highest confidence among the sources that matched that pixel.

#include <cstdint>
#include <vector>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

// Merged confidence: the winner's where some source matched; elsewhere the
// highest confidence any source had (texture seen, but no valid match).
class DisparityMerger {
 public:
  void reset();
  // Throws std::invalid_argument if the size or type differs from earlier sources.
  void add(const DisparityImage& source);
  int sourceCount() const { return sources_; }
  // Empty matrices before the first add().
  const DisparityImage& merged() const { return merged_; }

 private:
  DisparityImage merged_;
  cv::Mat best_valid_confidence_;  // CV_32FC1, -1 where no source matched yet
  int sources_ = 0;
};

// How a frame joins the merge, decided from its exposure label by the one rule
// that stereo_node and the experiments share (the camera's scheduler sets it,
// ExposureInfo carries it):
// - kSet: one of an exposure set, `index` of `size` (a cycle's nE frames, or an
//   adaptive probe's frames, each at another setting);
// - kGroup: merged with the frames_per_merge frames around it (auto, fixed,
//   sweep, or frames without a label);
// - kNone: not merged (the paper's probe: its settling frames are at settings
//   in transition and its samples 0.24 s apart);
// - kLost: `index` of a set of `size`, but taken at another exposure (mid
//   transition, or a command not taken): not merged, its place in the set
//   counts as held, so that the set completes without it.
struct MergeTag {
  enum class Kind { kSet, kGroup, kNone, kLost };
  Kind kind = Kind::kGroup;
  int index = 0;
  int size = 0;

  static MergeTag set(int index, int size) { return {Kind::kSet, index, size}; }
  static MergeTag group() { return {Kind::kGroup, 0, 0}; }
  static MergeTag none() { return {Kind::kNone, 0, 0}; }
  static MergeTag lost(int index, int size) { return {Kind::kLost, index, size}; }
  // The frame's data joins a merge (a set member or a group).
  bool merges() const { return kind == Kind::kSet || kind == Kind::kGroup; }
};

// Groups a stream of frames into exposure sets and merges each one as it
// completes. A frame tagged with its place in the cycle (cycle_index of
// n_exposures, from ExposureInfo) joins the current set; the set completes when
// it holds each of the n_exposures indices once, in any order, so a ramp
// up-down cycle (0 1 2 3 4 4 3 2 1 0) gives a full set every n_exposures frames.
// An index the set already holds starts a new set (frames were lost, or the
// ramp turned). Untagged frames (n_exposures = 0, or an index out of range) are
// merged in groups of frames_per_merge.
class CycleMerger {
 public:
  explicit CycleMerger(int frames_per_merge = 5);
  // True when this frame completed a cycle; merged() then holds its merge.
  bool add(const DisparityImage& frame, int cycle_index, int n_exposures);
  // The same by the frame's merge tag; a kNone frame is not merged (false),
  // a kLost one holds its place only (lose()).
  bool add(const DisparityImage& frame, const MergeTag& tag);
  // A kLost frame's place: the set holds its index without its data; true
  // when that completed a set holding at least one frame (merged() then has it).
  bool lose(const MergeTag& tag);
  const DisparityImage& merged() const { return merged_; }
  // Frames in the last completed set: the last mergedFrames() frames added
  // (lost places included).
  int mergedFrames() const { return merged_frames_; }

 private:
  DisparityMerger current_;
  DisparityImage merged_;
  int merged_frames_ = 0;
  uint64_t indices_seen_ = 0;  // bit i: the current set holds cycle index i
  bool set_tagged_ = false;    // the current set is of tagged frames
  int frames_per_merge_;
  int lost_ = 0;  // places of the current set held by lost frames

  // Starts a new set when `bit` is held already (or tagging or size changed).
  void place(bool tagged, uint64_t bit, bool size_changed);
  bool setDone(bool tagged, int n_exposures) const;
  void complete();
};

// One-shot merge of a set; throws std::invalid_argument on an empty set or mismatched sizes.
DisparityImage mergeByConfidence(const std::vector<DisparityImage>& sources);

}  // namespace hdr_stereo::stereo
