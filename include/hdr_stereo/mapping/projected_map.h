#pragma once

// The map projected onto the ground plane, as octomap_server's projected_map
// (a nav_msgs/OccupancyGrid for 2-D planners): a cell of the grid is occupied
// when an occupied voxel above it lies within the height band, else free when
// a free voxel does, else unknown. Occupied wins over free.

#include <octomap/OcTree.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace hdr_stereo::mapping {

// The most cells a projected map may have: 2^26 (64 MiB as an OccupancyGrid,
// an 8192 x 8192 grid, 2 km square at 25 cm). A tree's x-y extent can reach
// 65536 x 65536 keys (two voxels at opposite corners of a loaded file).
constexpr std::uint64_t kMaxProjectedMapCells = std::uint64_t{1} << 26;

class ProjectedMapTooLarge : public std::length_error {
 public:
  using std::length_error::length_error;
};

struct ProjectedMap {
  static constexpr std::int8_t kUnknown = -1;  // OccupancyGrid's values
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  double resolution = 0.0;  // cell edge = the tree's resolution [m]
  double origin_x = 0.0;    // world x, y of cell (0, 0)'s corner [m]
  double origin_y = 0.0;
  int width = 0;                   // cells along x
  int height = 0;                  // cells along y
  std::vector<std::int8_t> cells;  // row-major: cells[y * width + x]

  std::int8_t at(int x, int y) const { return cells[static_cast<std::size_t>(y) * width + x]; }
};

// The grid spans the x-y extent of every leaf of the tree (as octomap_server's,
// so that its size does not depend on the band); a voxel counts when its centre
// z lies strictly between min_z and max_z [m] (octomap_server's
// occupancy_min_z / occupancy_max_z). Pruned leaves count voxel by voxel: a
// big free leaf that reaches into the band marks every cell below it. An empty
// tree gives an empty grid. Throws ProjectedMapTooLarge, before allocating,
// for a grid of more than kMaxProjectedMapCells.
ProjectedMap projectMap(const octomap::OcTree& tree, double min_z, double max_z);

}  // namespace hdr_stereo::mapping
