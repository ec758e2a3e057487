#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>
#include <cstdio>
#include <string>

#include "hdr_stereo/mapping/ground_truth_comparison.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/map_statistics.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "mapping_test_util.h"
#include "middlebury_cloud.h"

namespace hdr_stereo::mapping {
namespace {

std::string tempPath(const std::string& extension) {
  return "/tmp/hdr_stereo_test_map_" + std::to_string(::getpid()) + extension;
}

std::unique_ptr<OccupancyMap> mappedScene(const char* scene = "Art") {
  auto map = std::make_unique<OccupancyMap>(OccupancyParams(), IntegrationParams());
  const auto pose = test::worldFromCamera();
  map->integrate(transformCloud(test::middleburyCloud(HDR_STEREO_DATA_DIR, scene), pose),
                 pose.translation().cast<float>());
  return map;
}

TEST(MapFile, OtReloadsIdentically) {
  const auto map = mappedScene();
  const std::string path = tempPath(".ot");
  map->save(path);
  const auto loaded = loadMap(path);
  std::remove(path.c_str());
  ASSERT_GT(map->tree().size(), 1000u);
  EXPECT_EQ(loaded->getResolution(), map->tree().getResolution());
  EXPECT_EQ(test::allNodes(*loaded), test::allNodes(map->tree()));
}

// .bt keeps occupancy only: every voxel reloads with the same occupied/free state.
TEST(MapFile, BtReloadsOccupancyIdentically) {
  const auto map = mappedScene();
  const std::string path = tempPath(".bt");
  const auto before = test::allNodes(map->tree());
  map->save(path);
  EXPECT_EQ(test::allNodes(map->tree()), before) << "saving must not change the live map";
  const auto loaded = loadMap(path);
  std::remove(path.c_str());
  const auto ours = test::voxelLogOdds(map->tree());
  const auto theirs = test::voxelLogOdds(*loaded);
  ASSERT_EQ(ours.size(), theirs.size());
  EXPECT_EQ(test::voxelsWhere(ours, map->tree(), true), test::voxelsWhere(theirs, *loaded, true));
  EXPECT_EQ(test::voxelsWhere(ours, map->tree(), false), test::voxelsWhere(theirs, *loaded, false));
}

TEST(MapFile, RejectsOtherExtensionsAndMissingFiles) {
  octomap::OcTree tree(0.25);
  EXPECT_THROW(saveMap(tree, tempPath(".pcd")), MapFileError);
  EXPECT_THROW(loadMap("/nonexistent/map.bt"), MapFileError);
  EXPECT_THROW(saveMap(tree, "/nonexistent/dir/map.bt"), MapFileError);
}

TEST(OccupancyMap, LoadReplacesTheMapAndResetEmptiesIt) {
  auto map = mappedScene();
  const std::string path = tempPath(".ot");
  map->save(path);
  OccupancyMap other{OccupancyParams(), IntegrationParams()};
  other.load(path);
  std::remove(path.c_str());
  EXPECT_EQ(test::allNodes(other.tree()), test::allNodes(map->tree()));
  EXPECT_EQ(other.statistics().occupied_voxels, map->statistics().occupied_voxels);
  map->reset();
  const MapStatistics stats = map->statistics();
  EXPECT_EQ(stats.occupied_voxels + stats.free_voxels, 0u);
  EXPECT_EQ(stats.clouds_integrated, 0u);
}

TEST(MapStatistics, CountsVoxelsAtMapResolutionAndTheIntegratedClouds) {
  const auto map = mappedScene();
  const MapStatistics stats = map->statistics();
  EXPECT_EQ(stats.resolution_m, 0.25);
  EXPECT_EQ(stats.clouds_integrated, 1u);
  EXPECT_GT(stats.points_integrated, 100000u);
  EXPECT_EQ(stats.occupied_voxels, occupiedVoxelKeys(map->tree()).size());
  EXPECT_EQ(stats.occupied_voxels + stats.free_voxels, test::voxelLogOdds(map->tree()).size());
  EXPECT_GT(stats.hit_voxels_last_cloud, 0u);
  EXPECT_GT(stats.memory_bytes, 0u);
  EXPECT_GT(stats.insertion_time_s, 0.0);
}

TEST(MapStatistics, PrunedLeavesCountAsTheVoxelsTheyCover) {
  octomap::OcTree tree(0.5);
  for (int x = 0; x < 2; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z)
        tree.updateNode(0.25 + 0.5 * x, 0.25 + 0.5 * y, 0.25 + 0.5 * z, true);
  ASSERT_EQ(tree.getNumLeafNodes(), 1u);  // pruned into one 1 m leaf
  EXPECT_EQ(treeStatistics(tree).occupied_voxels, 8u);
  EXPECT_EQ(occupiedVoxelKeys(tree).size(), 8u);
}

TEST(GroundTruthComparison, PrecisionAndRecallWithTolerance) {
  octomap::OcTree tree(1.0);
  tree.updateNode(0.5, 0.5, 0.5, true);   // matches the reference exactly
  tree.updateNode(3.5, 0.5, 0.5, true);   // one voxel off the reference at 2.5
  tree.updateNode(10.5, 0.5, 0.5, true);  // no reference near
  const std::vector<Eigen::Vector3d> reference = {{0.4, 0.6, 0.5},
                                                  {0.6, 0.4, 0.5},  // same voxel
                                                  {2.5, 0.5, 0.5},
                                                  {20.5, 0.5, 0.5}};
  const MapComparison tolerant = compareWithReference(tree, reference, 1);
  EXPECT_EQ(tolerant.map_voxels, 3u);
  EXPECT_EQ(tolerant.reference_voxels, 3u);
  EXPECT_DOUBLE_EQ(tolerant.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(tolerant.recall, 2.0 / 3.0);
  const MapComparison exact = compareWithReference(tree, reference, 0);
  EXPECT_DOUBLE_EQ(exact.precision, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(exact.recall, 1.0 / 3.0);
  EXPECT_THROW(compareWithReference(tree, reference, -1), std::invalid_argument);
}

TEST(HeightColour, RunsFromRedThroughTheHueWheel) {
  const Eigen::Vector3f low = heightColour(0.0, 0.0, 10.0);
  const Eigen::Vector3f high = heightColour(10.0, 0.0, 10.0);
  EXPECT_NE(low, high);
  EXPECT_EQ(high, Eigen::Vector3f(1.0f, 0.0f, 0.0f));  // h = 0: red, as octomap_server
  EXPECT_EQ(heightColour(-5.0, 0.0, 10.0), low);       // clamped below
}

}  // namespace
}  // namespace hdr_stereo::mapping
