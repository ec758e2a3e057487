#pragma once

// The camera's path through a scene: a static pose, or waypoints driven at a
// constant speed. Poses are of the left optical frame (x right, y down,
// z forward) in the world (x forward, y left, z up).

#include <Eigen/Geometry>

#include <vector>

namespace hdr_stereo::sim {

// A vehicle-style pose: position of the left camera's optical centre and its
// heading (yaw about world z, 0 = looking along +x, positive turns left),
// pitch (positive looks down) and roll (positive tilts right side down).
struct Waypoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

// world_from_camera of the left optical frame for a waypoint.
Eigen::Isometry3d opticalPose(const Waypoint& waypoint);

class Trajectory {
 public:
  Trajectory() = default;
  // Static when one waypoint; else driven through the waypoints at speed_mps,
  // heading interpolated linearly between waypoints, after start_hold_s at the
  // first one. After the last waypoint the camera stays there.
  Trajectory(std::vector<Waypoint> waypoints, double speed_mps, double start_hold_s = 0.0);

  Eigen::Isometry3d worldFromCamera(double time_s) const;
  // Time at which the last waypoint is reached [s] (0 when static).
  double duration() const { return duration_s_; }
  // Path length [m].
  double length() const { return length_m_; }
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  double speed() const { return speed_mps_; }

 private:
  std::vector<Waypoint> waypoints_{Waypoint{}};
  std::vector<double> arc_m_{0.0};  // path length at each waypoint
  double speed_mps_ = 0.0;
  double start_hold_s_ = 0.0;
  double length_m_ = 0.0;
  double duration_s_ = 0.0;
};

}  // namespace hdr_stereo::sim
