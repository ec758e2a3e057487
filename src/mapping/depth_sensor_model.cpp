#include "hdr_stereo/mapping/depth_sensor_model.h"

#include <cmath>
#include <limits>

namespace hdr_stereo::mapping {

PointUncertainty StereoDepthUncertainty::of(const Eigen::Vector3f& camera_point) const {
  if (!camera_point.allFinite()) return PointUncertainty();
  PointUncertainty u;
  u.range_sigma_m = static_cast<float>(rangeSigma(camera_point.norm()));
  u.footprint_m = static_cast<float>(footprint(camera_point.z()));
  return u;
}

double StereoDepthUncertainty::reliableRange(double voxel_m) const {
  if (!(disparity_sigma_px > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(reliableRangeSigma(voxel_m) * focal_px * baseline_m / disparity_sigma_px);
}

CloudUncertainty cloudUncertainty(const std::vector<Eigen::Vector3f>& camera_points,
                                  const StereoDepthUncertainty& rig) {
  CloudUncertainty uncertainty;
  uncertainty.reserve(camera_points.size());
  for (const Eigen::Vector3f& p : camera_points) uncertainty.push_back(rig.of(p));
  return uncertainty;
}

double inVoxelProbability(double sigma, double voxel) {
  if (!(sigma > 0.0)) return 1.0;
  return std::erf(voxel / (2.0 * std::sqrt(2.0) * sigma));
}

double spillProbability(double sigma, double voxel) {
  return 0.5 * (1.0 - inVoxelProbability(sigma, voxel));
}

double reliableRangeOf(double range, double sigma, double voxel) {
  if (!(sigma > 0.0)) return std::numeric_limits<double>::infinity();
  return range * std::sqrt(reliableRangeSigma(voxel) / sigma);
}

}  // namespace hdr_stereo::mapping
