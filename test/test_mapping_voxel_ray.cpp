#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <random>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"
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

// KeyQuantizer must give coordToKeyChecked's keys and range verdicts, also on
// voxel borders, at negative coordinates and at the edges of the tree.
TEST(KeyQuantizer, EqualsCoordToKeyChecked) {
  std::mt19937 rng(7);
  for (double resolution : {0.25, 0.1, 0.05, 0.01}) {
    octomap::OcTree tree(resolution);
    const KeyQuantizer quantizer(tree);
    const float edge = static_cast<float>(32768 * resolution);
    std::uniform_real_distribution<float> coord(-1.2f * edge, 1.2f * edge);
    std::uniform_int_distribution<int> voxel(-40000, 40000);
    for (int i = 0; i < 200000; ++i) {
      float c[3];
      for (float& v : c) {
        switch (i % 3) {
          case 0:
            v = coord(rng);
            break;
          case 1:
            v = static_cast<float>(voxel(rng) * resolution);
            break;  // on a border
          default:
            v = std::nextafter(static_cast<float>(voxel(rng) * resolution), 0.0f);
        }
      }
      octomap::OcTreeKey ours;
      octomap::OcTreeKey theirs;
      const bool ours_ok = quantizer.key(c[0], c[1], c[2], ours);
      const bool theirs_ok = tree.coordToKeyChecked(octomap::point3d(c[0], c[1], c[2]), theirs);
      ASSERT_EQ(ours_ok, theirs_ok) << c[0] << " " << c[1] << " " << c[2];
      if (ours_ok) {
        ASSERT_EQ(ours, theirs) << c[0] << " " << c[1] << " " << c[2];
      }
    }
    octomap::OcTreeKey key;
    EXPECT_FALSE(quantizer.key(std::nanf(""), 0.0f, 0.0f, key));
    for (float c : {edge, -edge, std::nextafter(edge, 0.0f), std::nextafter(-edge, 0.0f),
                    std::nextafter(edge, 2 * edge), std::nextafter(-edge, -2 * edge)}) {
      EXPECT_EQ(quantizer.key(c, 0.0f, 0.0f, key),
                tree.coordToKeyChecked(octomap::point3d(c, 0.0f, 0.0f), key))
          << c;
    }
  }
}

}  // namespace
}  // namespace hdr_stereo::mapping
