#pragma once

// Odometry-like pose error for experiments with the mapper: what a vehicle's
// localisation reports drifts from the true pose as a random walk in the
// distance travelled (position and heading), as wheel or visual odometry
// does. The simulator still renders from the true pose; only the reported
// pose (StereoFrame::world_from_camera) carries the error.

#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <string>

namespace hdr_stereo::sim {

struct OdometryNoiseParameters {
  // Random-walk growth of the position error per axis [m per sqrt(m) travelled].
  double position_m_per_sqrt_m = 0.0;
  // Random-walk growth of the heading (yaw) error [deg per sqrt(m) travelled].
  double yaw_deg_per_sqrt_m = 0.0;

  bool enabled() const { return position_m_per_sqrt_m > 0.0 || yaw_deg_per_sqrt_m > 0.0; }
  // Empty when valid, else a message naming the bad value and its range.
  std::string validate() const;
};

class OdometryNoise {
 public:
  OdometryNoise(const OdometryNoiseParameters& parameters, uint64_t seed);

  // The pose reported for `true_pose` (left optical frame in the world), the
  // error grown by the distance from the previous call's true pose.
  Eigen::Isometry3d reported(const Eigen::Isometry3d& true_pose);

  const Eigen::Vector3d& positionError() const { return position_error_; }
  double yawErrorRad() const { return yaw_error_rad_; }

 private:
  OdometryNoiseParameters parameters_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool started_ = false;
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_error_ = Eigen::Vector3d::Zero();
  double yaw_error_rad_ = 0.0;
};

}  // namespace hdr_stereo::sim
