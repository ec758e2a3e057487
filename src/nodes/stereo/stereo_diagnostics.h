#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <cstdint>
#include <functional>
#include <mutex>

#include "frame_drops.h"

namespace hdr_stereo_ros {

// stereo_node's /diagnostics (diagnostic_updater, as camera_node): the input
// rate (synchronised pairs and each of the four inputs), the output rate
// (disparity images), the matching time, and the frames dropped per reason.
// A missing camera_info or stamps that never pair show as images arriving
// without pairs; a camera_info the node cannot use as "camera_info" drops.
class StereoDiagnostics {
 public:
  // Counters since start, read once per report.
  struct Counts {
    std::uint64_t pairs = 0;
    std::uint64_t inputs[4] = {0, 0, 0, 0};  // left image, left info, right image, right info
    std::uint64_t disparities = 0;
  };
  StereoDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, FrameDrops& drops,
                    std::function<Counts()> counts);

  // Starts the 1 Hz reports (once `counts` can be called).
  void start();
  // The wall time one pair took to match [s].
  void matched(double seconds);

 private:
  void diagnoseRates(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_;
  FrameDrops& drops_;
  std::function<Counts()> counts_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer timer_;
  Counts last_;
  ros::WallTime last_time_;
  std::mutex mutex_;  // the matching times below
  std::uint64_t matched_ = 0;
  double matching_sum_s_ = 0.0;
  double matching_max_s_ = 0.0;
};

}  // namespace hdr_stereo_ros
