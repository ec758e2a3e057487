#include "hdr_stereo/mapping/projected_map.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

namespace hdr_stereo::mapping {

ProjectedMap projectMap(const octomap::OcTree& tree, double min_z, double max_z) {
  ProjectedMap map;
  map.resolution = tree.getResolution();
  if (tree.getRoot() == nullptr) return map;
  const unsigned depth = tree.getTreeDepth();
  // Key extent of all leaves: a leaf of depth d covers 2^(depth - d) keys per
  // axis from its index key (the key of its lowest corner).
  unsigned min_x = std::numeric_limits<unsigned>::max(), min_y = min_x;
  unsigned max_x = 0, max_y = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getIndexKey();
    const unsigned span = 1u << (depth - it.getDepth());
    min_x = std::min<unsigned>(min_x, key[0]);
    min_y = std::min<unsigned>(min_y, key[1]);
    max_x = std::max<unsigned>(max_x, key[0] + span - 1);
    max_y = std::max<unsigned>(max_y, key[1] + span - 1);
  }
  const std::uint64_t width = max_x - min_x + 1, height = max_y - min_y + 1;
  if (width * height > kMaxProjectedMapCells) {
    throw ProjectedMapTooLarge("the projected map would be " + std::to_string(width) + " x " +
                               std::to_string(height) + " cells, more than the " +
                               std::to_string(kMaxProjectedMapCells) + " it may have");
  }
  map.width = static_cast<int>(width);
  map.height = static_cast<int>(height);
  map.origin_x = tree.keyToCoord(static_cast<octomap::key_type>(min_x)) - 0.5 * map.resolution;
  map.origin_y = tree.keyToCoord(static_cast<octomap::key_type>(min_y)) - 0.5 * map.resolution;
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, ProjectedMap::kUnknown);

  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getIndexKey();
    const unsigned span = 1u << (depth - it.getDepth());
    bool in_band = false;  // a voxel centre of this leaf inside (min_z, max_z)
    for (unsigned k = 0; k < span && !in_band; ++k) {
      const double z = tree.keyToCoord(static_cast<octomap::key_type>(key[2] + k));
      in_band = z > min_z && z < max_z;
    }
    if (!in_band) continue;
    const std::int8_t value =
        tree.isNodeOccupied(*it) ? ProjectedMap::kOccupied : ProjectedMap::kFree;
    for (unsigned dy = 0; dy < span; ++dy) {
      std::int8_t* row =
          &map.cells[static_cast<std::size_t>(key[1] + dy - min_y) * map.width + (key[0] - min_x)];
      for (unsigned dx = 0; dx < span; ++dx) {
        if (value == ProjectedMap::kOccupied || row[dx] == ProjectedMap::kUnknown) row[dx] = value;
      }
    }
  }
  return map;
}

}  // namespace hdr_stereo::mapping
