#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <limits>
#include <map>

#include "hdr_stereo/mapping/cloud_integrator.h"
#include "hdr_stereo/mapping/depth_sensor_model.h"
#include "hdr_stereo/mapping/tree_update.h"
#include "mapping_test_util.h"
#include "middlebury_cloud.h"

namespace hdr_stereo::mapping {
namespace {

using test::voxelLogOdds;

const Eigen::Vector3f kOrigin(0.1f, 0.1f, 0.1f);
constexpr double kVoxel = 0.25;

// The reference rig: 8 mm lens on 6 um pixels (f = 1333.3 px), 90 mm baseline.
StereoDepthUncertainty referenceRig(double sigma_d) {
  StereoDepthUncertainty rig;
  rig.focal_px = 8.0e-3 / 6.0e-6;
  rig.baseline_m = 0.09;
  rig.disparity_sigma_px = sigma_d;
  return rig;
}

float logOdds(double p) {
  return static_cast<float>(std::log(p / (1.0 - p)));
}

TEST(DepthSensorModel, RangeSigmaAndReliableRangeFollowTheRig) {
  const StereoDepthUncertainty rig = referenceRig(0.2);
  // f B = 120 px m: 5^2 * 0.2 / 120.
  EXPECT_NEAR(rig.rangeSigma(5.0), 25.0 * 0.2 / 120.0, 1e-12);
  EXPECT_NEAR(rig.rangeSigma(10.0), 100.0 * 0.2 / 120.0, 1e-12);
  // Half a voxel of 0.25 m: sqrt(0.125 * 120 / 0.2) = sqrt(75).
  EXPECT_NEAR(rig.reliableRange(kVoxel), std::sqrt(75.0), 1e-12);
  EXPECT_NEAR(rig.rangeSigma(rig.reliableRange(kVoxel)), 0.125, 1e-12);
  EXPECT_TRUE(std::isinf(referenceRig(0.0).reliableRange(kVoxel)));
  // The footprint: z s / f.
  EXPECT_NEAR(rig.footprint(6.0), 6.0 * 6.0e-6 / 8.0e-3, 1e-12);
  // From a point: the range from the camera centre, the footprint from its depth.
  const PointUncertainty u = rig.of(Eigen::Vector3f(3.0f, 0.0f, 4.0f));
  EXPECT_NEAR(u.range_sigma_m, 25.0 * 0.2 / 120.0, 1e-7);
  EXPECT_NEAR(u.footprint_m, 4.0 * 6.0e-6 / 8.0e-3, 1e-9);
  EXPECT_NEAR(reliableRangeOf(5.0, rig.rangeSigma(5.0), kVoxel), std::sqrt(75.0), 1e-9);
}

TEST(DepthSensorModel, InVoxelProbabilityIsTheNormalsMassWithinHalfAVoxel) {
  // sigma = half a voxel: one sigma either side, erf(1 / sqrt 2).
  EXPECT_NEAR(inVoxelProbability(0.125, kVoxel), 0.6826894921370859, 1e-12);
  EXPECT_NEAR(spillProbability(0.125, kVoxel), 0.15865525393145707, 1e-12);
  // sigma = a quarter voxel: two sigma.
  EXPECT_NEAR(inVoxelProbability(0.0625, kVoxel), 0.9544997361036416, 1e-12);
  EXPECT_DOUBLE_EQ(inVoxelProbability(0.0, kVoxel), 1.0);
}

// `count` points at the centre of the voxel at `range` along `direction`.
PointCloud pointsAt(const octomap::OcTree& tree, const Eigen::Vector3f& direction, float range,
                    int count) {
  const octomap::point3d c = tree.keyToCoord(tree.coordToKey(
      octomap::point3d(kOrigin.x() + range * direction.x(), kOrigin.y() + range * direction.y(),
                       kOrigin.z() + range * direction.z())));
  return PointCloud(static_cast<std::size_t>(count), Eigen::Vector3f(c.x(), c.y(), c.z()));
}

TEST(DepthSensorModel, AHitsLogOddsIsScaledByItsInVoxelProbability) {
  octomap::OcTree tree(kVoxel);
  const Eigen::Vector3f direction = Eigen::Vector3f(0.8f, 0.36f, 0.48f).normalized();
  const PointCloud cloud = pointsAt(tree, direction, 5.0f, 40);
  const StereoDepthUncertainty rig = referenceRig(0.2);
  const float range = (cloud.front() - kOrigin).norm();
  const float sigma = static_cast<float>(rig.rangeSigma(range));
  const CloudUncertainty uncertainty(
      cloud.size(), PointUncertainty{sigma, static_cast<float>(rig.footprint(range))});
  CloudIntegrator integrator;  // depth model, hit threshold 2
  const IntegrationResult result = integrator.integrate(cloud, kOrigin, tree, &uncertainty);
  EXPECT_EQ(result.sensor_model, SensorModel::kDepth);
  ASSERT_EQ(result.hit_voxels, 1u);
  const auto voxels = voxelLogOdds(tree);
  const PackedKey hit = integrator.lastUpdate().hit_voxels.front();
  const float expected =
      static_cast<float>(logOdds(0.7) * inVoxelProbability(static_cast<double>(sigma), kVoxel));
  EXPECT_FLOAT_EQ(voxels.at(hit), expected);
  EXPECT_LT(expected, logOdds(0.7));
  // The cloud's range limit: where its sigma reaches half a voxel.
  EXPECT_NEAR(result.max_range_m, reliableRangeOf(range, sigma, kVoxel), 1e-6);
  // Free voxels: the ray up to the hit voxel, as the constant model's.
  EXPECT_GT(result.free_voxels, 15u);
}

TEST(DepthSensorModel, PointsBeyondHalfAVoxelOfSigmaAreNoHitsAndClearOnlyToTheirReliableRange) {
  octomap::OcTree tree(kVoxel);
  const Eigen::Vector3f direction = Eigen::Vector3f(0.6f, -0.48f, 0.64f).normalized();
  const PointCloud cloud = pointsAt(tree, direction, 12.0f, 50);
  const StereoDepthUncertainty rig = referenceRig(0.25);  // reliable to sqrt(60) = 7.75 m
  const float range = (cloud.front() - kOrigin).norm();
  const CloudUncertainty uncertainty(
      cloud.size(), PointUncertainty{static_cast<float>(rig.rangeSigma(range)), 0.01f});
  CloudIntegrator integrator;
  const IntegrationResult result = integrator.integrate(cloud, kOrigin, tree, &uncertainty);
  EXPECT_EQ(result.hit_voxels, 0u);
  EXPECT_EQ(result.far_points, 50u);
  EXPECT_EQ(result.clearing_rays, 1u);
  const auto voxels = voxelLogOdds(tree);
  ASSERT_FALSE(voxels.empty());
  const double reliable = rig.reliableRange(kVoxel);
  for (const auto& [key, log_odds] : voxels) {
    EXPECT_LT(log_odds, 0.0f);
    const octomap::point3d c = tree.keyToCoord(unpackKey(key));
    EXPECT_LE((c - octomap::point3d(kOrigin.x(), kOrigin.y(), kOrigin.z())).norm(),
              reliable + kVoxel);
  }
  // A cap below the reliable range wins.
  IntegrationParams capped;
  capped.max_range = 5.0;
  octomap::OcTree other(kVoxel);
  const auto near = pointsAt(other, direction, 6.0f, 10);
  const CloudUncertainty small(near.size(), PointUncertainty{0.01f, 0.01f});
  EXPECT_EQ(CloudIntegrator(capped).integrate(near, kOrigin, other, &small).hit_voxels, 0u);
}

TEST(DepthSensorModel, ABinNoFullerThanItsNeighboursSpillIsTheShellNotAHit) {
  octomap::OcTree tree(kVoxel);
  const Eigen::Vector3f direction(1.0f, 0.0f, 0.0f);
  // The surface's voxel at 7 m and the one behind it along the ray.
  PointCloud cloud = pointsAt(tree, direction, 7.0f, 200);
  const double sigma = 0.125;  // half a voxel: spill 0.159 of the surface's 0.683
  const double spill_count =
      spillProbability(sigma, kVoxel) / inVoxelProbability(sigma, kVoxel) * 200.0;  // 46.5 points
  const PointCloud shell = pointsAt(tree, direction, 7.25f, static_cast<int>(spill_count));
  cloud.insert(cloud.end(), shell.begin(), shell.end());
  // Footprints of a cloud of one point in 4 x 4 pixels: the face-on spill
  // (25 points) stays below the neighbour's (46), which decides here.
  const float footprint = 0.02f;
  const CloudUncertainty uncertainty(cloud.size(),
                                     PointUncertainty{static_cast<float>(sigma), footprint});
  CloudIntegrator integrator;
  IntegrationResult result = integrator.integrate(cloud, kOrigin, tree, &uncertainty);
  EXPECT_EQ(result.hit_voxels, 1u);
  EXPECT_EQ(result.shell_voxels, 1u);
  // More than the spill: a surface of its own.
  PointCloud two = pointsAt(tree, direction, 7.0f, 200);
  const PointCloud second = pointsAt(tree, direction, 7.25f, static_cast<int>(spill_count) + 2);
  two.insert(two.end(), second.begin(), second.end());
  const CloudUncertainty two_u(two.size(), PointUncertainty{static_cast<float>(sigma), footprint});
  octomap::OcTree fresh(kVoxel);
  result = integrator.integrate(two, kOrigin, fresh, &two_u);
  EXPECT_EQ(result.hit_voxels, 2u);
  EXPECT_EQ(result.shell_voxels, 0u);
}

TEST(DepthSensorModel, ABinNoFullerThanAFaceOnSurfacesSpillIsNoHit) {
  // What the voxel spans at 9 m on the reference rig, and the spill of a
  // surface in its neighbour at that range sigma.
  const StereoDepthUncertainty rig = referenceRig(0.15);
  const Eigen::Vector3f direction(0.0f, 0.6f, 0.8f);
  octomap::OcTree probe(kVoxel);
  const float range = (pointsAt(probe, direction, 9.0f, 1).front() - kOrigin).norm();
  const double sigma = rig.rangeSigma(range);
  const double footprint = rig.footprint(range);
  const double span = kVoxel * kVoxel / (footprint * footprint);
  const double face_on_spill = spillProbability(sigma, kVoxel) * span;
  ASSERT_GT(face_on_spill, 3.0);
  for (const int extra : {0, 1}) {
    octomap::OcTree tree(kVoxel);
    const int count = static_cast<int>(std::floor(face_on_spill)) + extra;
    const PointCloud cloud = pointsAt(tree, direction, 9.0f, count);
    const CloudUncertainty uncertainty(
        cloud.size(), PointUncertainty{static_cast<float>(sigma), static_cast<float>(footprint)});
    const IntegrationResult result =
        CloudIntegrator().integrate(cloud, kOrigin, tree, &uncertainty);
    EXPECT_EQ(result.hit_voxels, static_cast<std::size_t>(extra)) << count << " points";
    EXPECT_EQ(result.shell_voxels, static_cast<std::size_t>(1 - extra)) << count << " points";
  }
}

TEST(DepthSensorModel, WithoutUncertaintyOrWithTheConstantModelTheUpdateIsTheConstantOne) {
  const auto pose = test::worldFromCamera();
  const PointCloud camera_cloud = test::middleburyCloud(HDR_STEREO_DATA_DIR, "Art");
  const PointCloud cloud = transformCloud(camera_cloud, pose);
  const CloudUncertainty uncertainty = cloudUncertainty(camera_cloud, referenceRig(0.2));
  const Eigen::Vector3f origin = pose.translation().cast<float>();
  IntegrationParams constant;
  constant.sensor_model = SensorModel::kConstant;
  constant.max_range = 15.0;  // today's default, written out
  octomap::OcTree reference(kVoxel);
  const IntegrationResult expected = CloudIntegrator(constant).integrate(cloud, origin, reference);
  EXPECT_EQ(expected.sensor_model, SensorModel::kConstant);
  EXPECT_EQ(expected.max_range_m, 15.0);
  // The constant model ignores the uncertainty; max_range 0 is its 15 m.
  IntegrationParams constant_default;
  constant_default.sensor_model = SensorModel::kConstant;
  octomap::OcTree with_uncertainty(kVoxel);
  CloudIntegrator(constant_default).integrate(cloud, origin, with_uncertainty, &uncertainty);
  // The depth model without uncertainty falls back to it.
  octomap::OcTree fallback(kVoxel);
  const IntegrationResult fell_back = CloudIntegrator().integrate(cloud, origin, fallback);
  EXPECT_EQ(fell_back.sensor_model, SensorModel::kConstant);
  const auto expected_voxels = voxelLogOdds(reference);
  ASSERT_GT(expected_voxels.size(), 1000u);
  EXPECT_EQ(voxelLogOdds(with_uncertainty), expected_voxels);
  EXPECT_EQ(voxelLogOdds(fallback), expected_voxels);
  // The depth model with it is another map, with fewer and weaker hits.
  octomap::OcTree depth(kVoxel);
  const IntegrationResult depth_result =
      CloudIntegrator().integrate(cloud, origin, depth, &uncertainty);
  EXPECT_EQ(depth_result.sensor_model, SensorModel::kDepth);
  EXPECT_LE(depth_result.hit_voxels, expected.hit_voxels);
  EXPECT_NEAR(depth_result.max_range_m, referenceRig(0.2).reliableRange(kVoxel), 1e-3);
}

TEST(DepthSensorModel, RejectsAnUncertaintyOfAnotherSize) {
  octomap::OcTree tree(kVoxel);
  const CloudUncertainty one(1);
  EXPECT_THROW(CloudIntegrator().integrate({kOrigin, kOrigin}, kOrigin, tree, &one),
               std::invalid_argument);
  EXPECT_THROW(parseSensorModel("gaussian"), std::invalid_argument);
  EXPECT_EQ(parseSensorModel("constant"), SensorModel::kConstant);
  EXPECT_STREQ(sensorModelName(SensorModel::kDepth), "depth");
}

}  // namespace
}  // namespace hdr_stereo::mapping
