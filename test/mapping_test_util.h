#pragma once

// Helpers of the mapping tests: trees compared voxel by voxel at map resolution.

#include <octomap/OcTree.h>

#include <algorithm>
#include <map>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"

namespace hdr_stereo::test {

// Log-odds of every known voxel at map resolution (pruned leaves expanded).
inline std::map<mapping::PackedKey, float> voxelLogOdds(const octomap::OcTree& tree) {
  std::map<mapping::PackedKey, float> voxels;
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey base = it.getIndexKey();
    const int side = 1 << (max_depth - it.getDepth());
    for (int z = 0; z < side; ++z) {
      for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(base[0] + x),
                                       static_cast<octomap::key_type>(base[1] + y),
                                       static_cast<octomap::key_type>(base[2] + z));
          voxels[mapping::packKey(key)] = it->getLogOdds();
        }
      }
    }
  }
  return voxels;
}

// Voxels of `voxels` that are occupied (occupied == true) or free.
inline std::vector<mapping::PackedKey> voxelsWhere(
    const std::map<mapping::PackedKey, float>& voxels, const octomap::OcTree& tree, bool occupied) {
  std::vector<mapping::PackedKey> keys;
  for (const auto& [key, log_odds] : voxels) {
    if ((log_odds > tree.getOccupancyThresLog()) == occupied) keys.push_back(key);
  }
  return keys;
}

// |A n B| / |A u B| of two sorted key vectors (1 when both are empty).
inline double jaccard(const std::vector<mapping::PackedKey>& a,
                      const std::vector<mapping::PackedKey>& b) {
  std::vector<mapping::PackedKey> common;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(common));
  const std::size_t united = a.size() + b.size() - common.size();
  return united == 0 ? 1.0 : static_cast<double>(common.size()) / united;
}

// All nodes, inner ones included (key, depth, log-odds), in iteration order:
// equal for trees of equal structure, pruning and inner occupancy.
struct Leaf {
  mapping::PackedKey key;
  unsigned depth;
  float log_odds;
  bool operator==(const Leaf& o) const {
    return key == o.key && depth == o.depth && log_odds == o.log_odds;
  }
};
inline std::vector<Leaf> allNodes(const octomap::OcTree& tree) {
  std::vector<Leaf> out;
  for (auto it = tree.begin_tree(), end = tree.end_tree(); it != end; ++it) {
    out.push_back({mapping::packKey(it.getKey()), it.getDepth(), it->getLogOdds()});
  }
  return out;
}

}  // namespace hdr_stereo::test
