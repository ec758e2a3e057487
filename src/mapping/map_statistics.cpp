#include "hdr_stereo/mapping/map_statistics.h"

namespace hdr_stereo::mapping {

MapStatistics treeStatistics(const octomap::OcTree& tree) {
  MapStatistics stats;
  stats.resolution_m = tree.getResolution();
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const std::uint64_t voxels = std::uint64_t{1} << (3 * (max_depth - it.getDepth()));
    if (tree.isNodeOccupied(*it)) {
      stats.occupied_voxels += voxels;
    } else {
      stats.free_voxels += voxels;
    }
  }
  stats.memory_bytes = tree.memoryUsage();
  return stats;
}

}  // namespace hdr_stereo::mapping
