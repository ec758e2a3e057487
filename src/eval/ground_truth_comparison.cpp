#include "hdr_stereo/eval/ground_truth_comparison.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "hdr_stereo/mapping/occupied_voxels.h"

namespace hdr_stereo::eval {

using mapping::occupiedVoxelKeys;
using mapping::PackedKey;
using mapping::packKey;
using mapping::unpackKey;

namespace {

// How many voxels of `voxels` have a voxel of `others` within the tolerance.
std::size_t countMatched(const std::vector<PackedKey>& voxels,
                         const std::unordered_set<PackedKey>& others, int tolerance) {
  std::size_t matched = 0;
  for (PackedKey packed : voxels) {
    const octomap::OcTreeKey key = unpackKey(packed);
    bool found = false;
    for (int dz = -tolerance; dz <= tolerance && !found; ++dz) {
      for (int dy = -tolerance; dy <= tolerance && !found; ++dy) {
        for (int dx = -tolerance; dx <= tolerance && !found; ++dx) {
          const int x = key[0] + dx;
          const int y = key[1] + dy;
          const int z = key[2] + dz;
          if (x < 0 || y < 0 || z < 0 || x > 0xffff || y > 0xffff || z > 0xffff) continue;
          const octomap::OcTreeKey neighbour(static_cast<octomap::key_type>(x),
                                             static_cast<octomap::key_type>(y),
                                             static_cast<octomap::key_type>(z));
          found = others.count(packKey(neighbour)) > 0;
        }
      }
    }
    if (found) ++matched;
  }
  return matched;
}

std::vector<PackedKey> distinct(std::vector<PackedKey> keys) {
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

// The precision of the `judged` map voxels and the recall of the reference
// against the `found` ones (each set distinct).
MapComparison compareDistinct(const std::vector<PackedKey>& judged,
                              const std::vector<PackedKey>& found,
                              const std::vector<PackedKey>& reference, int tolerance_voxels) {
  MapComparison comparison;
  comparison.map_voxels = judged.size();
  comparison.reference_voxels = reference.size();
  comparison.matched_map = countMatched(
      judged, std::unordered_set<PackedKey>(reference.begin(), reference.end()), tolerance_voxels);
  comparison.matched_reference = countMatched(
      reference, std::unordered_set<PackedKey>(found.begin(), found.end()), tolerance_voxels);
  comparison.precision =
      judged.empty() ? 1.0 : static_cast<double>(comparison.matched_map) / judged.size();
  comparison.recall = reference.empty()
                          ? 1.0
                          : static_cast<double>(comparison.matched_reference) / reference.size();
  return comparison;
}

}  // namespace

MapComparison compareVoxels(const std::vector<PackedKey>& map_voxels,
                            const std::vector<PackedKey>& reference_voxels, int tolerance_voxels) {
  if (tolerance_voxels < 0) throw std::invalid_argument("tolerance_voxels must be >= 0");
  const std::vector<PackedKey> map = distinct(map_voxels);
  return compareDistinct(map, map, distinct(reference_voxels), tolerance_voxels);
}

namespace {

std::vector<PackedKey> referenceKeys(const octomap::OcTree& map,
                                     const std::vector<Eigen::Vector3d>& reference_points) {
  std::vector<PackedKey> reference;
  reference.reserve(reference_points.size());
  octomap::OcTreeKey key;
  for (const Eigen::Vector3d& p : reference_points) {
    if (p.allFinite() && map.coordToKeyChecked(p.x(), p.y(), p.z(), key)) {
      reference.push_back(packKey(key));
    }
  }
  return reference;
}

}  // namespace

MapComparison compareWithReference(const octomap::OcTree& map,
                                   const std::vector<Eigen::Vector3d>& reference_points,
                                   int tolerance_voxels) {
  return compareVoxels(occupiedVoxelKeys(map), referenceKeys(map, reference_points),
                       tolerance_voxels);
}

std::vector<PackedKey> voxelsWithinReach(const octomap::OcTree& map,
                                         const std::vector<PackedKey>& keys,
                                         const ReferenceReach& reach, int tolerance_voxels) {
  if (tolerance_voxels < 0) throw std::invalid_argument("tolerance_voxels must be >= 0");
  // A true voxel's centre lies within range_m; a map voxel within the
  // tolerance of it lies at most that many voxel diagonals farther.
  const double slack = std::sqrt(3.0) * tolerance_voxels * map.getResolution();
  const double reach_sq = std::pow(reach.range_m + slack, 2);
  std::vector<PackedKey> within;
  within.reserve(keys.size());
  for (const PackedKey packed : keys) {
    const octomap::point3d c = map.keyToCoord(unpackKey(packed));
    const Eigen::Vector3d centre(c.x(), c.y(), c.z());
    const bool reached = std::any_of(
        reach.viewpoints.begin(), reach.viewpoints.end(),
        [&](const Eigen::Vector3d& v) { return (centre - v).squaredNorm() <= reach_sq; });
    if (reached) within.push_back(packed);
  }
  return within;
}

MapComparison compareWithReference(const octomap::OcTree& map,
                                   const std::vector<Eigen::Vector3d>& reference_points,
                                   int tolerance_voxels, const ReferenceReach& reach) {
  const std::vector<PackedKey> occupied = occupiedVoxelKeys(map);
  const std::vector<PackedKey> judged = voxelsWithinReach(map, occupied, reach, tolerance_voxels);
  // Recall against every occupied voxel: a far voxel on a true surface still finds it.
  MapComparison comparison =
      compareDistinct(distinct(judged), distinct(occupied),
                      distinct(referenceKeys(map, reference_points)), tolerance_voxels);
  comparison.beyond_reach_voxels = occupied.size() - judged.size();
  return comparison;
}

MapComparison compareWithReference(const octomap::OcTree& map, const sim::VoxelSet& reference,
                                   int tolerance_voxels) {
  if (std::abs(reference.resolution_m - map.getResolution()) > 1e-9 * map.getResolution()) {
    throw std::invalid_argument("reference voxels of " + std::to_string(reference.resolution_m) +
                                " m against a map of " + std::to_string(map.getResolution()) +
                                " m");
  }
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(reference.keys.size());
  for (const Eigen::Vector3i& key : reference.keys) centres.push_back(reference.centre(key));
  return compareWithReference(map, centres, tolerance_voxels);
}

}  // namespace hdr_stereo::eval
