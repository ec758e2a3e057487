#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"
#include "hdr_stereo/sim/visible_surfaces.h"

namespace hdr_stereo::eval {

// Precision and recall of a map's occupied voxels against a reference (the
// voxels of the surfaces a perfect sensor would have seen, from the simulator's
// ground truth). A voxel counts as matched when a voxel of the other set lies
// within `tolerance_voxels` voxels along every axis (Chebyshev distance), which
// forgives the one-voxel quantisation jitter of a correct map.
struct MapComparison {
  std::size_t map_voxels = 0;         // occupied voxels of the map
  std::size_t reference_voxels = 0;   // distinct reference voxels
  std::size_t matched_map = 0;        // map voxels near a reference voxel
  std::size_t matched_reference = 0;  // reference voxels near a map voxel
  double precision = 0.0;             // matched_map / map_voxels (1 when the map is empty)
  // Occupied voxels beyond the reference's reach (ReferenceReach), not in map_voxels.
  std::size_t beyond_reach_voxels = 0;
  double recall = 0.0;  // matched_reference / reference_voxels (1 when empty)
};

// Compares two voxel key sets of the same resolution.
MapComparison compareVoxels(const std::vector<mapping::PackedKey>& map_voxels,
                            const std::vector<mapping::PackedKey>& reference_voxels,
                            int tolerance_voxels);

// The reference as points [m] in the map frame (voxel centres or surface samples
// at any density): each is keyed at the map's resolution, duplicates merged,
// points outside the map's range ignored.
MapComparison compareWithReference(const octomap::OcTree& map,
                                   const std::vector<Eigen::Vector3d>& reference_points,
                                   int tolerance_voxels = 1);

// Where a reference of visible surfaces was taken: the surfaces a perfect
// sensor saw from `viewpoints` within `range_m`. A map voxel farther than that
// from every viewpoint (a point the mapper took from beyond the reference's
// range) has no reference to be right or wrong against: it is counted in
// beyond_reach_voxels and left out of the precision. Recall is unchanged.
struct ReferenceReach {
  std::vector<Eigen::Vector3d> viewpoints;  // [m], map frame
  double range_m = 0.0;                     // [m]
};
MapComparison compareWithReference(const octomap::OcTree& map,
                                   const std::vector<Eigen::Vector3d>& reference_points,
                                   int tolerance_voxels, const ReferenceReach& reach);

// The voxels of `keys` within the reach (with the tolerance's slack, so that a
// voxel next to a true voxel at the edge of the range is judged).
std::vector<mapping::PackedKey> voxelsWithinReach(const octomap::OcTree& map,
                                                  const std::vector<mapping::PackedKey>& keys,
                                                  const ReferenceReach& reach,
                                                  int tolerance_voxels);

// The simulator's ground truth (visible-surface voxels). Its resolution must be
// the map's (throws std::invalid_argument otherwise): its voxel centres are
// OctoMap's at equal resolution, so the sets compare voxel for voxel.
MapComparison compareWithReference(const octomap::OcTree& map, const sim::VoxelSet& reference,
                                   int tolerance_voxels = 1);

}  // namespace hdr_stereo::eval
