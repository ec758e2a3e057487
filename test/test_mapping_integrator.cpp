#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "hdr_stereo/mapping/cloud_integrator.h"
#include "hdr_stereo/mapping/map_statistics.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/mapping/tree_update.h"
#include "mapping_test_util.h"
#include "middlebury_cloud.h"

namespace hdr_stereo::mapping {
namespace {

using test::voxelLogOdds;

const Eigen::Vector3f kOrigin(0.1f, 0.1f, 0.1f);

octomap::point3d toPoint3d(const Eigen::Vector3f& p) {
  return {p.x(), p.y(), p.z()};
}

float logOdds(double p) {
  return static_cast<float>(std::log(p / (1.0 - p)));
}

IntegrationParams paramsWithThreshold(int threshold) {
  IntegrationParams params;
  params.hit_threshold = threshold;
  return params;
}

// The voxels a ray from kOrigin to the centre of `end`'s voxel traverses (OctoMap's).
std::vector<PackedKey> rayKeys(const octomap::OcTree& tree, const Eigen::Vector3f& end) {
  octomap::KeyRay ray;
  EXPECT_TRUE(tree.computeRayKeys(toPoint3d(kOrigin),
                                  tree.keyToCoord(tree.coordToKey(toPoint3d(end))), ray));
  std::vector<PackedKey> keys;
  for (const auto& key : ray) keys.push_back(packKey(key));
  std::sort(keys.begin(), keys.end());
  return keys;
}

PackedKey keyOf(const octomap::OcTree& tree, const Eigen::Vector3f& p) {
  return packKey(tree.coordToKey(toPoint3d(p)));
}

TEST(CloudIntegrator, SinglePointGivesOneHitVoxelAndFreeVoxelsAlongTheRay) {
  octomap::OcTree tree(0.25);
  const Eigen::Vector3f point = kOrigin + 5.0f * Eigen::Vector3f(0.8f, 0.36f, 0.48f);
  CloudIntegrator integrator(paramsWithThreshold(1));
  const IntegrationResult result = integrator.integrate({point}, kOrigin, tree);
  EXPECT_EQ(result.hit_voxels, 1u);
  EXPECT_EQ(result.binned_points, 1u);

  const auto voxels = voxelLogOdds(tree);
  const std::vector<PackedKey> expected_free = rayKeys(tree, point);
  ASSERT_GT(expected_free.size(), 15u);  // 5 m of 25 cm voxels
  EXPECT_EQ(test::voxelsWhere(voxels, tree, true), std::vector<PackedKey>{keyOf(tree, point)});
  EXPECT_EQ(test::voxelsWhere(voxels, tree, false), expected_free);
  EXPECT_EQ(voxels.size(), expected_free.size() + 1);  // no voxel touched off the ray
  EXPECT_FLOAT_EQ(voxels.at(keyOf(tree, point)), logOdds(0.7));
  for (PackedKey key : expected_free) EXPECT_FLOAT_EQ(voxels.at(key), logOdds(0.4));

  const MapStatistics stats = treeStatistics(tree);
  EXPECT_EQ(stats.occupied_voxels, 1u);
  EXPECT_EQ(stats.free_voxels, expected_free.size());
}

TEST(CloudIntegrator, BinBelowHitThresholdGivesNoHit) {
  octomap::OcTree tree(0.25);
  // Two points in one voxel, three in another, off each other's rays.
  const Eigen::Vector3f a(3.1f, 0.1f, 0.1f);
  const Eigen::Vector3f b(0.1f, 3.1f, 0.1f);
  CloudIntegrator integrator(paramsWithThreshold(3));
  const IntegrationResult result = integrator.integrate(
      {a, a + Eigen::Vector3f(0.01f, 0.02f, 0.0f), b, b + Eigen::Vector3f(0.02f, 0.0f, 0.01f),
       b + Eigen::Vector3f(0.0f, 0.03f, 0.03f)},
      kOrigin, tree);
  EXPECT_EQ(result.binned_voxels, 2u);
  EXPECT_EQ(result.hit_voxels, 1u);
  const auto voxels = voxelLogOdds(tree);
  EXPECT_EQ(test::voxelsWhere(voxels, tree, true), std::vector<PackedKey>{keyOf(tree, b)});
  EXPECT_EQ(voxels.count(keyOf(tree, a)), 0u);  // neither hit nor free
  EXPECT_EQ(test::voxelsWhere(voxels, tree, false), rayKeys(tree, b));
}

TEST(CloudIntegrator, OccupiedWinsOverFreeInsideOneCloud) {
  octomap::OcTree tree(0.25);
  const Eigen::Vector3f near = kOrigin + Eigen::Vector3f(4.0f, 0.0f, 0.0f);
  const Eigen::Vector3f far = kOrigin + Eigen::Vector3f(8.0f, 0.0f, 0.0f);
  // Precondition: the far point's ray traverses the near point's voxel.
  const std::vector<PackedKey> far_ray = rayKeys(tree, far);
  ASSERT_TRUE(std::binary_search(far_ray.begin(), far_ray.end(), keyOf(tree, near)));

  CloudIntegrator integrator(paramsWithThreshold(1));
  integrator.integrate({far, near}, kOrigin, tree);
  const auto voxels = voxelLogOdds(tree);
  // One hit update and no miss update: exactly the hit log-odds.
  EXPECT_FLOAT_EQ(voxels.at(keyOf(tree, near)), logOdds(0.7));
  EXPECT_FLOAT_EQ(voxels.at(keyOf(tree, far)), logOdds(0.7));
  EXPECT_EQ(test::voxelsWhere(voxels, tree, true).size(), 2u);
  EXPECT_EQ(integrator.lastUpdate().free_voxels.size(), far_ray.size() - 1);
}

TEST(CloudIntegrator, PointsBeyondMaxRangeClearFreeSpaceUpToMaxRange) {
  const Eigen::Vector3f direction = Eigen::Vector3f(0.6f, -0.48f, 0.64f).normalized();
  const Eigen::Vector3f far = kOrigin + 20.0f * direction;
  IntegrationParams params = paramsWithThreshold(1);
  params.max_range = 10.0;

  octomap::OcTree tree(0.25);
  CloudIntegrator integrator(params);
  const IntegrationResult result = integrator.integrate({far}, kOrigin, tree);
  EXPECT_EQ(result.far_points, 1u);
  EXPECT_EQ(result.hit_voxels, 0u);
  EXPECT_EQ(result.clearing_rays, 1u);
  const auto voxels = voxelLogOdds(tree);
  EXPECT_TRUE(test::voxelsWhere(voxels, tree, true).empty());
  // OctoMap's clearing ray (discretized): towards the far voxel's centre, cut at max range.
  const octomap::point3d o = toPoint3d(kOrigin);
  const octomap::point3d cut =
      o + (tree.keyToCoord(tree.coordToKey(toPoint3d(far))) - o).normalized() * 10.0f;
  octomap::KeyRay ray;
  ASSERT_TRUE(tree.computeRayKeys(o, cut, ray));
  std::vector<PackedKey> expected;
  for (const auto& key : ray) expected.push_back(packKey(key));
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(test::voxelsWhere(voxels, tree, false), expected);
  ASSERT_GT(voxels.size(), 30u);
  for (const auto& [key, log_odds] : voxels) {
    const octomap::point3d c = tree.keyToCoord(unpackKey(key));
    EXPECT_LE((c - toPoint3d(kOrigin)).norm(), 10.0);
  }

  params.clear_beyond_max_range = false;
  octomap::OcTree untouched(0.25);
  CloudIntegrator(params).integrate({far}, kOrigin, untouched);
  EXPECT_EQ(untouched.size(), 0u);
}

// octomap_server's pointcloud_min/max_x/y/z: a box with its bounds, nothing
// non-finite inside.
TEST(PointBox, HoldsThePointsWithinItsBounds) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  PointBox box;
  EXPECT_FALSE(box.bounded());
  EXPECT_TRUE(box.contains({1e30f, -1e30f, 0}));
  EXPECT_FALSE(box.contains({nan, 0, 1})) << "NaN is in no box";
  box.min.z() = 0.0f;
  box.max.z() = 2.0f;
  EXPECT_TRUE(box.bounded());
  EXPECT_TRUE(box.contains({5, 0, 0.0f})) << "bounds included";
  EXPECT_TRUE(box.contains({-5, 3, 2.0f}));
  EXPECT_FALSE(box.contains({0, 0, -0.1f}));
  EXPECT_FALSE(box.contains({0, 0, 2.01f}));
  box.min.x() = -1.0f;
  box.max.x() = 4.0f;
  EXPECT_FALSE(box.contains({5, 0, 1}));
  EXPECT_TRUE(box.contains({1, 2, 1}));
}

TEST(CloudIntegrator, DropsNearAndNonFinitePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  octomap::OcTree tree(0.25);
  CloudIntegrator integrator(paramsWithThreshold(1));  // min_range 0.3 m
  const IntegrationResult result = integrator.integrate(
      {kOrigin + Eigen::Vector3f(0.2f, 0.0f, 0.0f), Eigen::Vector3f(nan, 1.0f, 1.0f),
       Eigen::Vector3f(1.0f, inf, 1.0f), Eigen::Vector3f(-inf, 1.0f, 1.0f)},
      kOrigin, tree);
  EXPECT_EQ(result.points, 4u);
  EXPECT_EQ(result.near_points, 1u);
  EXPECT_EQ(result.non_finite_points, 3u);
  EXPECT_EQ(result.binned_points, 0u);
  EXPECT_EQ(tree.size(), 0u);
}

TEST(CloudIntegrator, RejectsBadOriginAndParameters) {
  octomap::OcTree tree(0.25);
  CloudIntegrator integrator;
  EXPECT_THROW(integrator.integrate({}, Eigen::Vector3f(NAN, 0, 0), tree), std::invalid_argument);
  IntegrationParams params;
  params.hit_threshold = 0;
  EXPECT_THROW(CloudIntegrator{params}, std::invalid_argument);
  params = IntegrationParams();
  params.max_range = 5.0;
  params.min_range = params.max_range;
  EXPECT_THROW(CloudIntegrator{params}, std::invalid_argument);
  // max_range 0 (the sensor model's own) is the constant model's 15 m here.
  params.max_range = 0.0;
  params.min_range = kConstantModelMaxRange;
  EXPECT_THROW(CloudIntegrator{params}, std::invalid_argument);
}

struct MiddleburyCase {
  const char* scene;
  double resolution;
};

class AgainstOctoMap : public ::testing::TestWithParam<MiddleburyCase> {};

// With a hit threshold of 1 and no range limit, binning + ray tracing is what
// OctoMap's insertPointCloud(discretize=true) computes: the occupied and free
// voxels and their log-odds must agree.
TEST_P(AgainstOctoMap, EqualsInsertPointCloudDiscretized) {
  const auto pose = test::worldFromCamera();
  const PointCloud cloud =
      transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, GetParam().scene), pose);
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  octomap::Pointcloud octomap_cloud;
  for (const auto& p : cloud) {
    if (p.allFinite()) octomap_cloud.push_back(p.x(), p.y(), p.z());
  }
  ASSERT_GT(octomap_cloud.size(), 100000u);

  octomap::OcTree theirs(GetParam().resolution);
  theirs.insertPointCloud(octomap_cloud, toPoint3d(origin), -1.0, false, true);
  octomap::OcTree ours(GetParam().resolution);
  IntegrationParams params = paramsWithThreshold(1);
  params.min_range = 0.0;
  params.max_range = 1000.0;
  CloudIntegrator(params).integrate(cloud, origin, ours);

  const auto our_voxels = voxelLogOdds(ours);
  const auto their_voxels = voxelLogOdds(theirs);
  const auto our_occupied = test::voxelsWhere(our_voxels, ours, true);
  const auto their_occupied = test::voxelsWhere(their_voxels, theirs, true);
  const double occupied_jaccard = test::jaccard(our_occupied, their_occupied);
  const double free_jaccard = test::jaccard(test::voxelsWhere(our_voxels, ours, false),
                                            test::voxelsWhere(their_voxels, theirs, false));
  RecordProperty("occupied_jaccard", std::to_string(occupied_jaccard));
  std::cout << GetParam().scene << " @ " << GetParam().resolution << " m: occupied "
            << our_occupied.size() << " vs " << their_occupied.size() << ", Jaccard occupied "
            << occupied_jaccard << ", free " << free_jaccard << "\n";
  EXPECT_GE(occupied_jaccard, 0.99);
  EXPECT_GE(free_jaccard, 0.99);
  EXPECT_TRUE(our_voxels == their_voxels) << "log-odds differ somewhere";
}

INSTANTIATE_TEST_SUITE_P(Middlebury, AgainstOctoMap,
                         ::testing::Values(MiddleburyCase{"Aloe", 0.25},
                                           MiddleburyCase{"Moebius", 0.25},
                                           MiddleburyCase{"Art", 0.1}));

// With range limits the two differ only where OctoMap tests the range of the
// voxel centre and we test the point's: the maps stay nearly equal.
TEST(AgainstOctoMapWithMaxRange, NearlyEqualsInsertPointCloudDiscretized) {
  const auto pose = test::worldFromCamera();
  const PointCloud cloud =
      transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, "Books"), pose);
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  octomap::Pointcloud octomap_cloud;
  for (const auto& p : cloud) {
    if (p.allFinite()) octomap_cloud.push_back(p.x(), p.y(), p.z());
  }
  octomap::OcTree theirs(0.25);
  theirs.insertPointCloud(octomap_cloud, toPoint3d(origin), 10.0, false, true);
  octomap::OcTree ours(0.25);
  IntegrationParams params = paramsWithThreshold(1);
  params.min_range = 0.0;
  params.max_range = 10.0;
  const IntegrationResult result = CloudIntegrator(params).integrate(cloud, origin, ours);
  ASSERT_GT(result.far_points, 1000u);  // the case is exercised

  const auto our_voxels = voxelLogOdds(ours);
  const auto their_voxels = voxelLogOdds(theirs);
  EXPECT_GE(test::jaccard(test::voxelsWhere(our_voxels, ours, true),
                          test::voxelsWhere(their_voxels, theirs, true)),
            0.99);
  EXPECT_GE(test::jaccard(test::voxelsWhere(our_voxels, ours, false),
                          test::voxelsWhere(their_voxels, theirs, false)),
            0.99);
}

// The binning shortcuts (runs inside a voxel's inner box, cached voxels known
// to lie inside the range limits) must count exactly what the plain per-point
// filter counts, also where the range limits cut through voxels.
TEST(CloudIntegrator, BinningEqualsPlainPerPointFilter) {
  const auto pose = test::worldFromCamera();
  const PointCloud cloud = transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, "Art"), pose);
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  for (double resolution : {0.25, 0.1}) {
    octomap::OcTree tree(resolution);
    // Limits at the cloud's 20th and 80th range percentiles cut through its surfaces.
    std::vector<float> ranges;
    for (const Eigen::Vector3f& p : cloud) {
      if (p.allFinite()) ranges.push_back((p - origin).norm());
    }
    std::sort(ranges.begin(), ranges.end());
    IntegrationParams params;
    params.min_range = ranges[ranges.size() / 5];
    params.max_range = ranges[ranges.size() * 4 / 5];
    params.hit_threshold = 3;
    std::map<PackedKey, int> bins;
    std::set<PackedKey> far;
    std::size_t near_points = 0;
    std::size_t far_points = 0;
    std::size_t binned = 0;
    const float min_sq = static_cast<float>(params.min_range * params.min_range);
    const float max_sq = static_cast<float>(params.max_range * params.max_range);
    for (const Eigen::Vector3f& p : cloud) {
      if (!p.allFinite()) continue;
      const float range_sq = (p - origin).squaredNorm();
      octomap::OcTreeKey key;
      ASSERT_TRUE(tree.coordToKeyChecked(toPoint3d(p), key));
      if (range_sq < min_sq) {
        ++near_points;
      } else if (range_sq > max_sq) {
        ++far_points;
        far.insert(packKey(key));
      } else {
        ++bins[packKey(key)];
        ++binned;
      }
    }
    std::vector<PackedKey> expected_hits;
    for (const auto& [key, count] : bins) {
      if (count >= params.hit_threshold) expected_hits.push_back(key);
    }
    ASSERT_GT(near_points, 1000u);
    ASSERT_GT(far_points, 1000u);

    CloudIntegrator integrator(params);
    CloudUpdate update;
    const IntegrationResult result = integrator.computeUpdate(cloud, origin, tree, update);
    EXPECT_EQ(result.near_points, near_points);
    EXPECT_EQ(result.far_points, far_points);
    EXPECT_EQ(result.binned_points, binned);
    EXPECT_EQ(result.binned_voxels, bins.size());
    std::sort(update.hit_voxels.begin(), update.hit_voxels.end());
    EXPECT_EQ(update.hit_voxels, expected_hits) << "at " << resolution << " m";
    EXPECT_LE(result.clearing_rays, far.size());
  }
}

// Two threads (binning halves merged, rays shared) and the default threshold
// give the same map as one.
TEST(CloudIntegrator, TwoThreadsGiveTheSameMap) {
  const auto pose = test::worldFromCamera();
  IntegrationParams params;
  octomap::OcTree one(0.1);
  octomap::OcTree two(0.1);
  CloudIntegrator single(params);
  params.threads = 2;
  CloudIntegrator dual(params);
  for (const char* scene : {"Dolls", "Cloth1"}) {
    const PointCloud cloud =
        transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, scene), pose);
    const IntegrationResult a = single.integrate(cloud, pose.translation().cast<float>(), one);
    const IntegrationResult b = dual.integrate(cloud, pose.translation().cast<float>(), two);
    EXPECT_EQ(a.binned_points, b.binned_points);
    EXPECT_EQ(a.non_finite_points, b.non_finite_points);
    EXPECT_EQ(a.far_points, b.far_points);
    EXPECT_EQ(a.binned_voxels, b.binned_voxels);
    EXPECT_EQ(a.hit_voxels, b.hit_voxels);
    EXPECT_EQ(a.free_voxels, b.free_voxels);
  }
  EXPECT_EQ(test::allNodes(one), test::allNodes(two));
}

// applyUpdate must leave the tree as OctoMap's own non-lazy updates do, also
// when a map already holds (pruned) voxels from earlier clouds.
TEST(TreeUpdate, EqualsNonLazyUpdateNode) {
  octomap::OcTree ours(0.25);
  octomap::OcTree theirs(0.25);
  CloudIntegrator integrator;
  for (int i = 0; i < 4; ++i) {
    const auto pose = test::worldFromCamera(0.2 * i);
    const PointCloud cloud = transformCloud(
        test::middleburyCloud(HDR_STEREO_DATA_DIR, test::middleburyScenes()[i]), pose);
    CloudUpdate update;
    integrator.computeUpdate(cloud, pose.translation().cast<float>(), ours, update);
    applyUpdate(update, ours);
    for (PackedKey key : update.free_voxels) theirs.updateNode(unpackKey(key), false, false);
    for (PackedKey key : update.hit_voxels) theirs.updateNode(unpackKey(key), true, false);
  }
  EXPECT_TRUE(voxelLogOdds(ours) == voxelLogOdds(theirs));
  EXPECT_EQ(test::allNodes(ours), test::allNodes(theirs));
}

}  // namespace
}  // namespace hdr_stereo::mapping
