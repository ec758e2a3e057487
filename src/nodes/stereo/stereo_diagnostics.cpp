#include "stereo_diagnostics.h"

#include <algorithm>

namespace hdr_stereo_ros {

StereoDiagnostics::StereoDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, FrameDrops& drops,
                                     std::function<Counts()> counts)
    // Named by the private namespace, not the process: in a nodelet manager
    // every nodelet's statuses would otherwise carry the manager's name.
    : nh_(nh), drops_(drops), counts_(std::move(counts)), updater_(nh, pnh, pnh.getNamespace()) {
  updater_.setHardwareID("none");
  updater_.add("stereo pairs", this, &StereoDiagnostics::diagnoseRates);
  updater_.add("frame drops", &drops_, &FrameDrops::diagnose);
}

void StereoDiagnostics::start() {
  last_time_ = ros::WallTime::now();
  // Wall time: diagnostics go on while a bag or the simulator pauses the clock.
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0),
                               [this](const ros::WallTimerEvent&) { updater_.update(); });
}

void StereoDiagnostics::matched(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++matched_;
  matching_sum_s_ += seconds;
  matching_max_s_ = std::max(matching_max_s_, seconds);
}

void StereoDiagnostics::diagnoseRates(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const Counts now = counts_();
  const ros::WallTime time = ros::WallTime::now();
  const double period = std::max((time - last_time_).toSec(), 1e-3);
  const auto rate = [period](std::uint64_t later, std::uint64_t earlier) {
    return static_cast<double>(later - earlier) / period;
  };
  const std::uint64_t pairs = now.pairs - last_.pairs;
  const std::uint64_t images = now.inputs[0] - last_.inputs[0] + now.inputs[2] - last_.inputs[2];
  if (pairs > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "matching stereo pairs");
  } else if (images > 0) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "images arrive but form no synchronized pair (missing camera_info, or stamps "
                   "that differ under exact sync)");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no input since the last report");
  }
  status.addf("input pair rate [Hz]", "%.2f", rate(now.pairs, last_.pairs));
  const char* names[4] = {"left image", "left camera_info", "right image", "right camera_info"};
  for (int i = 0; i < 4; ++i) {
    status.addf(std::string(names[i]) + " rate [Hz]", "%.2f", rate(now.inputs[i], last_.inputs[i]));
  }
  status.addf("disparity output rate [Hz]", "%.2f", rate(now.disparities, last_.disparities));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status.addf("matching time mean [ms]", "%.2f",
                matched_ > 0 ? 1e3 * matching_sum_s_ / static_cast<double>(matched_) : 0.0);
    status.addf("matching time max [ms]", "%.2f", 1e3 * matching_max_s_);
    status.add("pairs matched since last report", matched_);
    matched_ = 0;
    matching_sum_s_ = 0.0;
    matching_max_s_ = 0.0;
  }
  status.add("pairs since start", now.pairs);
  last_ = now;
  last_time_ = time;
}

}  // namespace hdr_stereo_ros
