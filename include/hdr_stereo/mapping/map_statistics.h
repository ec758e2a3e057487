#pragma once

#include <octomap/OcTree.h>

#include <cstdint>

namespace hdr_stereo::mapping {

// Statistics of an occupancy map (the fields of hdr_stereo/MapStats).
struct MapStatistics {
  double resolution_m = 0.0;            // voxel edge length [m]
  std::uint64_t occupied_voxels = 0;    // occupied voxels at map resolution (voxel fill)
  std::uint64_t free_voxels = 0;        // free voxels at map resolution
  std::uint64_t memory_bytes = 0;       // memory of the octree [bytes]
  std::uint64_t clouds_integrated = 0;  // since start or reset
  std::uint64_t points_integrated = 0;  // points binned since start or reset
  std::uint64_t hit_voxels_last_cloud = 0;
  double insertion_time_s = 0.0;  // wall time of the last integration [s]
  // The last cloud's: its sensor model ("depth" or "constant"; "" before a
  // cloud) and the range beyond which its points were no hits [m].
  const char* sensor_model_last_cloud = "";
  double max_range_last_cloud_m = 0.0;
};

// The tree's part of the statistics: resolution, voxel counts (a pruned leaf
// counts as the voxels it covers) and memory; the counters are left at 0.
MapStatistics treeStatistics(const octomap::OcTree& tree);

}  // namespace hdr_stereo::mapping
