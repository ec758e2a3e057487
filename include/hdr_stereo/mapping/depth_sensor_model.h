#pragma once

// The depth sensor model of a stereo rig: how far a point's range may be off,
// and what that makes of the evidence it gives the map (an inverse sensor model
// that follows the rig's depth uncertainty instead of octomap_server's constant
// hit and miss probabilities).
//
// A disparity error of sigma_d pixels moves a point at depth z by
// sigma_z = z^2 sigma_d / (f B) (f focal length [pixels], B baseline [m]); along
// its ray, at range r >= z, by r z sigma_d / (f B) <= r^2 sigma_d / (f B). The
// model takes the bound, r^2 sigma_d / (f B): exact on the optical axis, at most
// r / z (1.25 in the corners of the reference rig's image) too large elsewhere.
// sigma_d is what the package measures on its frames
// (stereo::estimateDisparityNoise), f and B are the rig's, the voxel is the map's.

#include <Eigen/Core>
#include <vector>

namespace hdr_stereo::mapping {

// What one point of a cloud knows of its own accuracy.
struct PointUncertainty {
  float range_sigma_m = 0.0f;  // standard deviation of its range along its ray [m]
  float footprint_m = 0.0f;    // edge of the square one point stands for at its depth [m]
};
// One per point of a cloud, in the cloud's order.
using CloudUncertainty = std::vector<PointUncertainty>;

// A rig's depth uncertainty for one frame.
struct StereoDepthUncertainty {
  double focal_px = 0.0;            // f [pixels]
  double baseline_m = 0.0;          // B [m]
  double disparity_sigma_px = 0.0;  // sigma_d, measured on the frame [pixels]
  int subsampling = 1;              // pixels per point along each image axis

  // sigma along the ray of a point at `range` [m] (the r^2 bound above).
  double rangeSigma(double range) const {
    return range * range * disparity_sigma_px / (focal_px * baseline_m);
  }
  // What one point stands for at `depth` (z s / f) [m].
  double footprint(double depth) const { return depth * subsampling / focal_px; }
  // The point at `camera_point` (left optical frame) [m].
  PointUncertainty of(const Eigen::Vector3f& camera_point) const;
  // The range where the range sigma reaches half a voxel of edge `voxel_m`:
  // sqrt(voxel / 2 * f B / sigma_d) [m]; infinite when sigma_d is 0.
  double reliableRange(double voxel_m) const;
};

// One per point of `camera_points` (left optical frame; non-finite points get
// zeros, the integrator drops them anyway).
CloudUncertainty cloudUncertainty(const std::vector<Eigen::Vector3f>& camera_points,
                                  const StereoDepthUncertainty& rig);

// The probability that a point whose range has standard deviation `sigma` lies
// in the voxel (of edge `voxel`) its measurement falls in the centre of, along
// the ray: erf(voxel / (2 sqrt(2) sigma)); 1 when sigma is 0.
double inVoxelProbability(double sigma, double voxel);

// The share of such a point's probability beyond one voxel face:
// (1 - inVoxelProbability) / 2, what a surface spills into its neighbour along the ray.
double spillProbability(double sigma, double voxel);

// The range sigma beyond which a point is no hit: half a voxel (its range then
// stays within its voxel with the probability of one sigma).
inline double reliableRangeSigma(double voxel) {
  return 0.5 * voxel;
}

// The range at which a point of range sigma `sigma` at range `range` would have a
// sigma of half a voxel, for sigma proportional to range^2.
double reliableRangeOf(double range, double sigma, double voxel);

}  // namespace hdr_stereo::mapping
