#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <vector>

#include "hdr_stereo/mapping/voxel_ray.h"

namespace hdr_stereo::mapping {
namespace {

std::vector<octomap::OcTreeKey> traced(const octomap::OcTree& tree, const octomap::point3d& a,
                                       const octomap::point3d& b) {
  std::vector<octomap::OcTreeKey> keys;
  traceVoxelRay(tree, a, b, [&](const octomap::OcTreeKey& key) { keys.push_back(key); });
  return keys;
}

std::vector<octomap::OcTreeKey> octomapRay(const octomap::OcTree& tree, const octomap::point3d& a,
                                           const octomap::point3d& b) {
  octomap::KeyRay ray;
  EXPECT_TRUE(tree.computeRayKeys(a, b, ray));
  return std::vector<octomap::OcTreeKey>(ray.begin(), ray.end());
}

// Our DDA must visit exactly OctoMap's voxels, in order, for any ray: random
// ones, rays to voxel centres (the integrator's), and axis-aligned ones.
TEST(VoxelRay, EqualsComputeRayKeys) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> coord(-20.0f, 20.0f);
  for (double resolution : {0.1, 0.25, 0.05}) {
    octomap::OcTree tree(resolution);
    for (int i = 0; i < 20000; ++i) {
      const octomap::point3d origin(coord(rng) * 0.1f, coord(rng) * 0.1f, coord(rng) * 0.1f);
      octomap::point3d end(coord(rng), coord(rng), coord(rng));
      if (i % 3 == 1) end = tree.keyToCoord(tree.coordToKey(end));
      if (i % 7 == 2) end = octomap::point3d(origin.x(), origin.y(), end.z());
      if (i % 11 == 3) end = octomap::point3d(end.x(), origin.y(), origin.z());
      ASSERT_EQ(traced(tree, origin, end), octomapRay(tree, origin, end))
          << "ray " << i << " at " << resolution << " m from " << origin << " to " << end;
    }
  }
}

TEST(VoxelRay, SameVoxelVisitsNothing) {
  octomap::OcTree tree(0.25);
  EXPECT_TRUE(
      traced(tree, octomap::point3d(0.01f, 0.01f, 0.01f), octomap::point3d(0.2f, 0.2f, 0.2f))
          .empty());
}

TEST(VoxelRay, OutsideTreeIsRejected) {
  octomap::OcTree tree(0.01);  // +-327 m of key range
  int visits = 0;
  EXPECT_FALSE(traceVoxelRay(tree, octomap::point3d(0, 0, 0), octomap::point3d(1000, 0, 0),
                             [&](const octomap::OcTreeKey&) { ++visits; }));
  EXPECT_EQ(visits, 0);
}

}  // namespace
}  // namespace hdr_stereo::mapping
