#include "hdr_stereo/mapping/occupied_voxels.h"

#include <algorithm>
#include <cmath>

namespace hdr_stereo::mapping {

std::vector<PackedKey> occupiedVoxelKeys(const octomap::OcTree& tree) {
  std::vector<PackedKey> keys;
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey base = it.getIndexKey();  // the leaf's lowest corner key
    const int side = 1 << (max_depth - it.getDepth());
    for (int z = 0; z < side; ++z) {
      for (int y = 0; y < side; ++y) {
        for (int x = 0; x < side; ++x) {
          keys.push_back(packKey(octomap::OcTreeKey(static_cast<octomap::key_type>(base[0] + x),
                                                    static_cast<octomap::key_type>(base[1] + y),
                                                    static_cast<octomap::key_type>(base[2] + z))));
        }
      }
    }
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

namespace {

std::vector<OccupiedCell> leafCells(const octomap::OcTree& tree, bool occupied) {
  std::vector<OccupiedCell> cells;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it) != occupied) continue;
    const octomap::point3d c = it.getCoordinate();
    cells.push_back({Eigen::Vector3d(c.x(), c.y(), c.z()), it.getSize(), it.getDepth()});
  }
  return cells;
}

}  // namespace

std::vector<OccupiedCell> occupiedCells(const octomap::OcTree& tree) {
  return leafCells(tree, true);
}

std::vector<OccupiedCell> freeCells(const octomap::OcTree& tree) {
  return leafCells(tree, false);
}

Eigen::Vector3f heightColour(double z, double min_z, double max_z) {
  // As octomap_server: h = (1 - normalised height) * 0.8, then HSV(h, 1, 1).
  double h =
      max_z > min_z ? (1.0 - std::min(std::max((z - min_z) / (max_z - min_z), 0.0), 1.0)) : 1.0;
  h *= 0.8;
  const double s = 1.0;
  const double v = 1.0;
  h -= std::floor(h);
  h *= 6;
  const int i = static_cast<int>(std::floor(h));
  double f = h - i;
  if (!(i & 1)) f = 1 - f;  // if i is even
  const double m = v * (1 - s);
  const double n = v * (1 - s * f);
  switch (i) {
    case 6:
    case 0:
      return Eigen::Vector3f(v, n, m);
    case 1:
      return Eigen::Vector3f(n, v, m);
    case 2:
      return Eigen::Vector3f(m, v, n);
    case 3:
      return Eigen::Vector3f(m, n, v);
    case 4:
      return Eigen::Vector3f(n, m, v);
    case 5:
      return Eigen::Vector3f(v, m, n);
    default:
      return Eigen::Vector3f(1, 0.5, 0.5);
  }
}

}  // namespace hdr_stereo::mapping
