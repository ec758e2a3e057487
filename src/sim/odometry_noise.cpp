#include "hdr_stereo/sim/odometry_noise.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::sim {

std::string OdometryNoiseParameters::validate() const {
  std::ostringstream error;
  if (!(position_m_per_sqrt_m >= 0.0 && position_m_per_sqrt_m <= 1.0)) {
    error << "pose noise position_m_per_sqrt_m = " << position_m_per_sqrt_m << " (allowed 0..1)";
  } else if (!(yaw_deg_per_sqrt_m >= 0.0 && yaw_deg_per_sqrt_m <= 10.0)) {
    error << "pose noise yaw_deg_per_sqrt_m = " << yaw_deg_per_sqrt_m << " (allowed 0..10)";
  }
  return error.str();
}

OdometryNoise::OdometryNoise(const OdometryNoiseParameters& parameters, uint64_t seed)
    : parameters_(parameters), rng_(seed ^ 0x0d0e7e1ull) {
  const std::string error = parameters.validate();
  if (!error.empty()) throw std::invalid_argument(error);
}

Eigen::Isometry3d OdometryNoise::reported(const Eigen::Isometry3d& true_pose) {
  const Eigen::Vector3d position = true_pose.translation();
  if (started_) {
    // Variance grows linearly with distance: sigma^2 per metre.
    const double root_distance = std::sqrt((position - last_position_).norm());
    if (root_distance > 0.0) {
      for (int axis = 0; axis < 3; ++axis) {
        position_error_[axis] += parameters_.position_m_per_sqrt_m * root_distance * normal_(rng_);
      }
      yaw_error_rad_ +=
          parameters_.yaw_deg_per_sqrt_m * M_PI / 180.0 * root_distance * normal_(rng_);
    }
  }
  started_ = true;
  last_position_ = position;
  Eigen::Isometry3d pose = true_pose;
  pose.linear() = Eigen::AngleAxisd(yaw_error_rad_, Eigen::Vector3d::UnitZ()) * true_pose.linear();
  pose.translation() = position + position_error_;
  return pose;
}

}  // namespace hdr_stereo::sim
