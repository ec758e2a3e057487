#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <hdr_stereo/DisparityStats.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "hdr_stereo/common/drop_log.h"

namespace hdr_stereo_ros {

// Frames stereo_node could not match, counted per reason ("unpaired", "image",
// "camera_info", "opencv", "matcher") for diagnostics and disparity_stats, and
// logged per reason at most once per period with the count, so that one bad
// input does not hide another. Thread-safe.
class FrameDrops {
 public:
  explicit FrameDrops(double log_period_s = 5.0) : drops_(log_period_s) {}

  // reason: the short fixed name; what: the details for the log.
  void report(const std::string& reason, const std::string& what);
  // A drop that is expected in a normal run (a pair skipped while the matcher
  // was busy): counted as report() counts it, logged at DEBUG only.
  void skip(const std::string& reason, const std::string& what);
  // The totals and per-reason counts into the frame's statistics message.
  void fill(hdr_stereo::DisparityStats& stats) const;
  // Diagnostic task: WARN when frames were dropped since the last call.
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

 private:
  mutable std::mutex mutex_;
  hdr_stereo::DropLog drops_;
  std::uint64_t total_at_last_diagnosis_ = 0;
};

}  // namespace hdr_stereo_ros
