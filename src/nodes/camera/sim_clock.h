#pragma once

// camera_node's time, apart from the grab loop: frame stamps to ROS time, and
// on the simulator the clock it drives and the pace it keeps.
//
// Frames carry the backend's stamp (wall clock on hardware, scene time on the
// simulator). On the simulator with ~publish_clock the node drives /clock
// with scene time from ~clock_start, paced at ~rate_factor x real time;
// without it, scene time is shifted to the wall clock at the first frame. It
// waits for a stereo node to connect (~wait_for_stereo) and for the N of each
// probe sample (~wait_for_probe_stats), so that the limits do not depend on
// how fast the machine runs the stereo node. A real camera keeps its own
// time: nothing here waits or paces then.

#include <ros/ros.h>

#include <cstdint>
#include <functional>
#include <optional>

namespace hdr_stereo_ros {

class SimClock {
 public:
  struct Params {
    bool simulated = true;
    bool publish_clock = false;
    double rate_factor = 1.0;  // x real time, 0: as fast as possible
    bool wait_for_probe_stats = true;
    double stats_wait_timeout_s = 5.0;  // wall time
    double wait_for_stereo_s = 0.0;     // wall time
    double clock_start_s = 1.0;         // ROS time of scene time 0 on /clock
  };
  // The private parameters; throws ParameterError on a bad one.
  static Params readParams(const ros::NodeHandle& pnh, bool simulated);

  // `spin_callbacks` serves the node's callback queue while waiting;
  // `running` is false once the node is to stop.
  SimClock(ros::NodeHandle& nh, const Params& params, std::function<void()> spin_callbacks,
           std::function<bool()> running);

  const Params& params() const { return params_; }

  // The ROS time of a frame stamp (the offset is fixed at the first frame).
  ros::Time rosStamp(double stamp_s);
  // The frame stamp of a ROS time (inverse of rosStamp).
  double sceneStamp(const ros::Time& stamp) const;
  bool started() const { return stamp_offset_s_.has_value(); }

  // /clock at `stamp`, with ~publish_clock.
  void publishClock(const ros::Time& stamp);
  // Until `connected()` (the stereo node's topics) or ~wait_for_stereo passes.
  void awaitStereoNode(const std::function<bool()>& connected);
  // While `awaiting(stamp_s)` (the scheduler waits for this probe frame's N),
  // at most ~stats_wait_timeout; a frame period once a wait has timed out,
  // until disparity_stats come again (onStats).
  void awaitProbeStats(double stamp_s, double frame_period_s, bool stereo_connected,
                       const std::function<bool(double)>& awaiting);
  void onStats() { stats_silent_ = false; }
  uint64_t statsWaitsTimedOut() const { return stats_waits_timed_out_; }
  // Sleeps until the next frame is due at ~rate_factor x real time.
  void pace(double stamp_s, double frame_period_s);

 private:
  Params params_;
  std::function<void()> spin_callbacks_;
  std::function<bool()> running_;
  ros::Publisher clock_pub_;
  std::optional<double> stamp_offset_s_;  // ROS time - frame stamp
  std::optional<double> pace_scene_s_;    // pacing reference: scene stamp ...
  ros::WallTime pace_wall_;               // ... at this wall time
  uint64_t stats_waits_timed_out_ = 0;
  bool stats_silent_ = false;  // a probe wait timed out, no disparity_stats since
};

}  // namespace hdr_stereo_ros
