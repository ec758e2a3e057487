// The map of a simulated drive against the simulator's ground truth: clouds
// from the renderer's true depth along the trajectory, integrated through the
// poses, must cover the visible surfaces (recall) and little else (precision);
// and the comparison itself on a few voxels.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hdr_stereo/eval/ground_truth_comparison.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"
#include "hdr_stereo/sim/visible_surfaces.h"

namespace hdr_stereo::mapping {
namespace {

constexpr double kResolution = 0.25;
constexpr double kMaxRange = kConstantModelMaxRange;
constexpr double kTimeStep = 0.2;

// The organised cloud a perfect stereo sensor gives at `pose` (NaN: no surface).
PointCloud trueDepthCloud(sim::SceneRenderer& renderer, const StereoCameraModel& model,
                          const Eigen::Isometry3d& pose) {
  cv::Mat1f luminance, depth;
  renderer.render(pose, model, &luminance, &depth);
  PointCloud cloud;
  cloud.reserve(static_cast<std::size_t>(model.width) * model.height);
  const float nan = std::nanf("");
  for (int v = 0; v < model.height; ++v) {
    for (int u = 0; u < model.width; ++u) {
      const float z = depth(v, u);
      if (!std::isfinite(z)) {
        cloud.emplace_back(nan, nan, nan);
        continue;
      }
      cloud.emplace_back(static_cast<float>((u - model.cx) * z / model.fx),
                         static_cast<float>((v - model.cy) * z / model.fy), z);
    }
  }
  return transformCloud(cloud, pose);
}

TEST(GroundTruth, TrueDepthDriveMapsTheVisibleSurfaces) {
  sim::SceneRenderer renderer(
      sim::loadSceneFile(std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/shadow_obstacle.yaml"));
  const StereoCameraModel model = StereoCameraModel::reference(640, 480);
  OccupancyParams occupancy;
  occupancy.resolution = kResolution;
  IntegrationParams integration;
  integration.hit_threshold = 1;
  integration.max_range = kMaxRange;
  OccupancyMap map(occupancy, integration);
  const sim::Trajectory& trajectory = renderer.scene().trajectory;
  std::vector<double> times;
  for (double t = 0.0; t < trajectory.duration(); t += kTimeStep) times.push_back(t);
  times.push_back(trajectory.duration());
  for (double t : times) {
    renderer.setTime(t);
    const Eigen::Isometry3d pose = trajectory.worldFromCamera(t);
    map.integrate(trueDepthCloud(renderer, model, pose), pose.translation().cast<float>());
  }

  sim::VisibleSurfaceOptions options;
  options.resolution_m = kResolution;
  options.max_range_m = kMaxRange;
  options.time_step_s = kTimeStep;
  const sim::VoxelSet truth = sim::computeVisibleSurfaceVoxels(&renderer, model, options);
  ASSERT_GT(truth.size(), 1000u);
  const eval::MapComparison comparison = eval::compareWithReference(map.tree(), truth, 1);
  const eval::MapComparison exact = eval::compareWithReference(map.tree(), truth, 0);
  std::cout << times.size() << " clouds: " << comparison.map_voxels << " occupied, "
            << comparison.reference_voxels << " visible; tolerance 1: precision "
            << comparison.precision << " recall " << comparison.recall
            << "; tolerance 0: precision " << exact.precision << " recall " << exact.recall << "\n";
  EXPECT_GE(comparison.precision, 0.95);
  EXPECT_GE(comparison.recall, 0.95);
  EXPECT_LE(exact.precision, comparison.precision);

  sim::VoxelSet other_resolution = truth;
  other_resolution.resolution_m = 0.1;
  EXPECT_THROW(eval::compareWithReference(map.tree(), other_resolution, 1), std::invalid_argument);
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
  const eval::MapComparison tolerant = eval::compareWithReference(tree, reference, 1);
  EXPECT_EQ(tolerant.map_voxels, 3u);
  EXPECT_EQ(tolerant.reference_voxels, 3u);
  EXPECT_DOUBLE_EQ(tolerant.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(tolerant.recall, 2.0 / 3.0);
  const eval::MapComparison exact = eval::compareWithReference(tree, reference, 0);
  EXPECT_DOUBLE_EQ(exact.precision, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(exact.recall, 1.0 / 3.0);
  EXPECT_THROW(eval::compareWithReference(tree, reference, -1), std::invalid_argument);
}

// A voxel hit from beyond the reference's range of every viewpoint is neither
// right nor wrong: counted apart, out of the precision; recall unchanged.
TEST(GroundTruthComparison, VoxelsBeyondTheReferencesReachAreNotJudged) {
  octomap::OcTree tree(1.0);
  tree.updateNode(0.5, 0.5, 0.5, true);   // on the reference
  tree.updateNode(5.5, 0.5, 0.5, true);   // off it, within reach: wrong
  tree.updateNode(30.5, 0.5, 0.5, true);  // off it, beyond reach: not judged
  tree.updateNode(12.5, 0.5, 0.5, true);  // beyond reach but next to a true voxel
  const std::vector<Eigen::Vector3d> reference = {{0.5, 0.5, 0.5}, {11.5, 0.5, 0.5}};
  const eval::ReferenceReach reach{{{0.0, 0.5, 0.5}}, 11.6};
  const eval::MapComparison all = eval::compareWithReference(tree, reference, 1);
  const eval::MapComparison judged = eval::compareWithReference(tree, reference, 1, reach);
  EXPECT_EQ(all.map_voxels, 4u);
  EXPECT_DOUBLE_EQ(all.precision, 2.0 / 4.0);
  EXPECT_EQ(judged.map_voxels, 3u);
  EXPECT_EQ(judged.beyond_reach_voxels, 1u);
  EXPECT_DOUBLE_EQ(judged.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(judged.recall, all.recall);
  EXPECT_DOUBLE_EQ(judged.recall, 1.0);
  // Without the tolerance's slack the voxel next to the edge is out of reach too.
  const eval::MapComparison exact = eval::compareWithReference(tree, reference, 0, reach);
  EXPECT_EQ(exact.beyond_reach_voxels, 2u);
}

}  // namespace
}  // namespace hdr_stereo::mapping
