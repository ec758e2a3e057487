#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"

namespace hdr_stereo::mapping {

// The occupied voxels at map resolution (pruned leaves expanded), sorted. The
// paper's voxel fill is their number.
std::vector<PackedKey> occupiedVoxelKeys(const octomap::OcTree& tree);

// An occupied leaf of the tree as drawn: a cube `size` [m] wide at `centre` [m].
// Pruned leaves stay one big cube, as octomap_server draws them.
struct OccupiedCell {
  Eigen::Vector3d centre;
  double size;
  unsigned depth;  // tree depth of the leaf (tree depth = map resolution)
};
std::vector<OccupiedCell> occupiedCells(const octomap::OcTree& tree);
// The free leaves, drawn the same way (octomap_server's free_cells_vis_array).
std::vector<OccupiedCell> freeCells(const octomap::OcTree& tree);

// RGB in [0, 1] of a height: octomap_server's heightMapColor, a hue wheel from
// red (low) through the rainbow, h in [0, 1] mapped from [min_z, max_z].
Eigen::Vector3f heightColour(double z, double min_z, double max_z);

}  // namespace hdr_stereo::mapping
