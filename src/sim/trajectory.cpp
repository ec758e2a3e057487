#include "hdr_stereo/sim/trajectory.h"

#include <algorithm>
#include <cmath>

namespace hdr_stereo::sim {

namespace {
constexpr double kDegToRad = M_PI / 180.0;

double wrapAngleDeg(double angle) {
  angle = std::fmod(angle + 180.0, 360.0);
  if (angle < 0.0) angle += 360.0;
  return angle - 180.0;
}
}  // namespace

Eigen::Isometry3d opticalPose(const Waypoint& waypoint) {
  // Vehicle body: x forward, y left, z up; positive pitch about body y looks down.
  const Eigen::Matrix3d world_from_body =
      (Eigen::AngleAxisd(waypoint.yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(waypoint.pitch_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(waypoint.roll_deg * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::Matrix3d body_from_optical;
  body_from_optical.col(0) = -Eigen::Vector3d::UnitY();  // optical x: right
  body_from_optical.col(1) = -Eigen::Vector3d::UnitZ();  // optical y: down
  body_from_optical.col(2) = Eigen::Vector3d::UnitX();   // optical z: forward
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = world_from_body * body_from_optical;
  pose.translation() = waypoint.position;
  return pose;
}

Trajectory::Trajectory(std::vector<Waypoint> waypoints, double speed_mps, double start_hold_s)
    : waypoints_(std::move(waypoints)), speed_mps_(speed_mps), start_hold_s_(start_hold_s) {
  if (waypoints_.empty()) waypoints_.push_back(Waypoint{});
  arc_m_.assign(1, 0.0);
  for (size_t i = 1; i < waypoints_.size(); ++i) {
    arc_m_.push_back(arc_m_.back() + (waypoints_[i].position - waypoints_[i - 1].position).norm());
  }
  length_m_ = arc_m_.back();
  duration_s_ =
      (waypoints_.size() > 1 && speed_mps_ > 0.0) ? start_hold_s_ + length_m_ / speed_mps_ : 0.0;
}

Eigen::Isometry3d Trajectory::worldFromCamera(double time_s) const {
  if (waypoints_.size() == 1 || speed_mps_ <= 0.0) return opticalPose(waypoints_.front());
  const double s = std::clamp((time_s - start_hold_s_) * speed_mps_, 0.0, length_m_);
  size_t i = std::upper_bound(arc_m_.begin(), arc_m_.end(), s) - arc_m_.begin();
  i = std::clamp<size_t>(i, 1, waypoints_.size() - 1);
  const Waypoint& a = waypoints_[i - 1];
  const Waypoint& b = waypoints_[i];
  const double segment = arc_m_[i] - arc_m_[i - 1];
  const double f = segment > 0.0 ? (s - arc_m_[i - 1]) / segment : 1.0;
  Waypoint w;
  w.position = a.position + f * (b.position - a.position);
  w.yaw_deg = a.yaw_deg + f * wrapAngleDeg(b.yaw_deg - a.yaw_deg);
  w.pitch_deg = a.pitch_deg + f * (b.pitch_deg - a.pitch_deg);
  w.roll_deg = a.roll_deg + f * (b.roll_deg - a.roll_deg);
  return opticalPose(w);
}

}  // namespace hdr_stereo::sim
