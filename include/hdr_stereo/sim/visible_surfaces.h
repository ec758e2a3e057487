#pragma once

// Ground truth for the map: the surfaces a perfect sensor sees along a scene's
// trajectory, as the set of voxels they occupy at a resolution. Voxel keys are
// floor(p / resolution) per axis, so a voxel's centre is (key + 0.5) *
// resolution, the same centres as OctoMap's at that resolution.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace hdr_stereo::sim {

struct VoxelSet {
  double resolution_m = 0.1;
  std::vector<Eigen::Vector3i> keys;  // sorted (x, then y, then z), unique
  // Per key, the range [m] from the camera at which the trajectory first saw it
  // (where the maps' errors grow: the depth error goes with the range squared).
  std::vector<float> first_range_m;

  static Eigen::Vector3i keyOf(const Eigen::Vector3d& point, double resolution_m);
  Eigen::Vector3d centre(const Eigen::Vector3i& key) const {
    return (key.cast<double>().array() + 0.5).matrix() * resolution_m;
  }
  bool contains(const Eigen::Vector3i& key) const;
  bool containsPoint(const Eigen::Vector3d& point) const {
    return contains(keyOf(point, resolution_m));
  }
  size_t size() const { return keys.size(); }
};

struct VisibleSurfaceOptions {
  double resolution_m = 0.1;
  double max_range_m = mapping::kConstantModelMaxRange;  // farther are not "seen"
  double time_step_s = 0.2;  // trajectory sampled at this interval, and at its end
  // Pixels sampled: every pixel_step-th; 0 chooses it so that a voxel at
  // max_range spans at least two samples.
  int pixel_step = 0;
};

// Voxels hit by the left eye's rays over the trajectory (static scenes: the one pose).
VoxelSet computeVisibleSurfaceVoxels(SceneRenderer* renderer, const StereoCameraModel& model,
                                     const VisibleSurfaceOptions& options = {});

}  // namespace hdr_stereo::sim
