#include "sim_clock.h"

#include <rosgraph_msgs/Clock.h>

#include <algorithm>
#include <utility>

#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

SimClock::Params SimClock::readParams(const ros::NodeHandle& pnh, bool simulated) {
  Params p;
  p.simulated = simulated;
  p.publish_clock = typedParam(pnh, "publish_clock", false);
  p.rate_factor =
      boundedParam(pnh, "rate_factor", 1.0, 0.0, 1000.0, "x real time (0: as fast as possible)");
  p.wait_for_probe_stats = typedParam(pnh, "wait_for_probe_stats", true);
  p.stats_wait_timeout_s = boundedParam(pnh, "stats_wait_timeout", 5.0, 0.0, 600.0, "s wall time");
  p.wait_for_stereo_s =
      boundedParam(pnh, "wait_for_stereo", 0.0, 0.0, 600.0, "s wall time (sim backend)");
  p.clock_start_s = boundedParam(pnh, "clock_start", 1.0, 0.0, 1e9, "s of ROS time");
  if (p.publish_clock && !simulated) {
    throw ParameterError("parameter ~publish_clock needs ~backend sim");
  }
  return p;
}

SimClock::SimClock(ros::NodeHandle& nh, const Params& params, std::function<void()> spin_callbacks,
                   std::function<bool()> running)
    : params_(params), spin_callbacks_(std::move(spin_callbacks)), running_(std::move(running)) {
  // Every tick matters to a sim-time node (timers, stamps): a deep queue, as
  // /clock messages are tiny, so a briefly stalled subscriber misses none.
  if (params_.publish_clock) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 100);
}

ros::Time SimClock::rosStamp(double stamp_s) {
  if (!stamp_offset_s_) {
    if (!params_.simulated) {
      stamp_offset_s_ = 0.0;  // the backend stamps with the wall clock
    } else if (params_.publish_clock) {
      // Scene time starts at clock_start (not 0: ROS reads time 0 as "unset").
      stamp_offset_s_ = params_.clock_start_s;
    } else {
      stamp_offset_s_ = ros::WallTime::now().toSec() - stamp_s;
    }
  }
  return ros::Time(stamp_s + *stamp_offset_s_);
}

double SimClock::sceneStamp(const ros::Time& stamp) const {
  return stamp.toSec() - stamp_offset_s_.value_or(0.0);
}

void SimClock::publishClock(const ros::Time& stamp) {
  if (!params_.publish_clock) return;
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  clock_pub_.publish(clock);
}

void SimClock::awaitStereoNode(const std::function<bool()>& connected) {
  // The simulator can wait for its consumers, so that even the first probe's
  // frames reach the stereo node: a publisher of disparity_stats and
  // subscribers of both eyes' images and infos.
  if (!params_.simulated || params_.wait_for_stereo_s <= 0.0) return;
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(params_.wait_for_stereo_s);
  for (int waited = 0; running_() && !connected(); ++waited) {
    // Sim-time nodes started meanwhile (rosbag record) see valid time: the
    // scene's start, which the first frame then carries (10 Hz).
    if (params_.publish_clock && waited % 10 == 0) publishClock(ros::Time(params_.clock_start_s));
    if (ros::WallTime::now() > deadline) {
      ROS_WARN("camera_node: no stereo node connected within %.1f s (~wait_for_stereo); starting",
               params_.wait_for_stereo_s);
      return;
    }
    ros::WallDuration(0.01).sleep();
    spin_callbacks_();
  }
  // Connections complete one topic at a time; give the last ones a moment.
  ros::WallDuration(0.5).sleep();
  spin_callbacks_();
}

void SimClock::awaitProbeStats(double stamp_s, double frame_period_s, bool stereo_connected,
                               const std::function<bool(double)>& awaiting) {
  // Only a simulated camera can wait; and only for a stereo node that is there.
  if (!params_.simulated || !params_.wait_for_probe_stats || !stereo_connected) return;
  // Once a wait has timed out, the stereo node is connected but silent (it
  // drops every pair, or pairs none): one frame period per probe frame then,
  // until its disparity_stats come again, not ~stats_wait_timeout each time.
  const double timeout_s = stats_silent_ ? std::min(params_.stats_wait_timeout_s, frame_period_s)
                                         : params_.stats_wait_timeout_s;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (running_() && awaiting(stamp_s)) {
    if (ros::WallTime::now() > deadline) {
      ++stats_waits_timed_out_;
      if (!stats_silent_) {
        ROS_WARN(
            "camera_node: no disparity_stats for probe frame %.3f within %.1f s (wall); "
            "waiting at most a frame period per probe frame until they come again",
            stamp_s, params_.stats_wait_timeout_s);
      }
      stats_silent_ = true;
      break;
    }
    ros::WallDuration(0.001).sleep();
    spin_callbacks_();
  }
  // The pause is not the camera's: do not catch up on it.
  pace_scene_s_.reset();
}

void SimClock::pace(double stamp_s, double frame_period_s) {
  if (!params_.simulated || params_.rate_factor <= 0.0) return;
  const ros::WallTime now = ros::WallTime::now();
  if (!pace_scene_s_) {
    pace_scene_s_ = stamp_s;
    pace_wall_ = now;
  }
  // The next frame is due one frame period (scaled) after this one.
  const double due = (stamp_s - *pace_scene_s_ + frame_period_s) / params_.rate_factor;
  const ros::WallTime when = pace_wall_ + ros::WallDuration(due);
  if (when > now) {
    (when - now).sleep();
  } else if ((now - when).toSec() > 2.0 * frame_period_s / params_.rate_factor) {
    pace_scene_s_.reset();  // fell behind: run on at the rate from here, no burst
  }
}

}  // namespace hdr_stereo_ros
