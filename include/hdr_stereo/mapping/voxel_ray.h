#pragma once

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hdr_stereo::mapping {

// The voxels a ray from `origin` to `end` traverses, the voxel of `end` excluded:
// the 3-D DDA of Amanatides & Woo in key space, step for step the arithmetic of
// OctoMap's computeRayKeys (same float/double mix, same tie-breaking), so that
// the free voxels are exactly OctoMap's. Calls visit(const OcTreeKey&) for each
// traversed voxel instead of filling a KeyRay, so that tracing allocates nothing
// and the caller deduplicates as it goes. Returns false (visiting nothing) when
// either end lies outside the tree.
template <typename Visit>
bool traceVoxelRay(const octomap::OcTree& tree, const octomap::point3d& origin,
                   const octomap::point3d& end, Visit&& visit) {
  octomap::OcTreeKey key_origin;
  octomap::OcTreeKey key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) {
    return false;
  }
  if (key_origin == key_end) return true;
  visit(key_origin);

  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();

  int step[3];
  double t_max[3];
  double t_delta[3];
  octomap::OcTreeKey current = key_origin;
  for (unsigned i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : (direction(i) < 0.0 ? -1 : 0);
    if (step[i] != 0) {
      double voxel_border = tree.keyToCoord(current[i]);
      voxel_border += static_cast<float>(step[i] * resolution * 0.5);
      t_max[i] = (voxel_border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }

  while (true) {
    unsigned dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current[dim] = static_cast<octomap::key_type>(current[dim] + step[dim]);
    t_max[dim] += t_delta[dim];
    if (current == key_end) break;
    // Length travelled to the border of the current voxel: past the end, done.
    if (std::min(std::min(t_max[0], t_max[1]), t_max[2]) > length) break;
    visit(current);
  }
  return true;
}

}  // namespace hdr_stereo::mapping
