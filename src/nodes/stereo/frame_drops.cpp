#include "frame_drops.h"

#include <ros/console.h>
#include <ros/time.h>

namespace hdr_stereo_ros {

void FrameDrops::report(const std::string& reason, const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!drops_.count(reason, ros::WallTime::now().toSec())) return;
  ROS_ERROR("stereo_node: frame dropped (%s): %s [%llu dropped for this reason]", reason.c_str(),
            what.c_str(), static_cast<unsigned long long>(drops_.count(reason)));
}

void FrameDrops::skip(const std::string& reason, const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  drops_.countQuietly(reason);
  ROS_DEBUG("stereo_node: frame skipped (%s): %s [%llu dropped for this reason]", reason.c_str(),
            what.c_str(), static_cast<unsigned long long>(drops_.count(reason)));
}

void FrameDrops::fill(hdr_stereo::DisparityStats& stats) const {
  std::lock_guard<std::mutex> lock(mutex_);
  stats.frames_dropped = drops_.total();
  for (const auto& [reason, count] : drops_.counts()) {
    stats.drop_reasons.push_back(reason);
    stats.drop_counts.push_back(count);
  }
}

void FrameDrops::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t total = drops_.total();
  if (total > total_at_last_diagnosis_) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "%llu frames dropped since the last report",
                    static_cast<unsigned long long>(total - total_at_last_diagnosis_));
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "no frame dropped since the last report");
  }
  total_at_last_diagnosis_ = total;
  status.add("frames dropped", total);
  for (const auto& [reason, count] : drops_.counts()) status.add("dropped: " + reason, count);
}

}  // namespace hdr_stereo_ros
