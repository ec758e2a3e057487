// Map ground truth: the voxels of the surfaces a perfect sensor sees.
#include <gtest/gtest.h>

#include <cmath>

#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/visible_surfaces.h"

namespace hdr_stereo::sim {
namespace {

TEST(VoxelSet, KeysAndCentresMatchOctomapConvention) {
  EXPECT_EQ(VoxelSet::keyOf(Eigen::Vector3d(0.05, -0.05, 1.0), 0.1), Eigen::Vector3i(0, -1, 10));
  VoxelSet set;
  set.resolution_m = 0.1;
  EXPECT_TRUE(set.centre(Eigen::Vector3i(0, -1, 10)).isApprox(Eigen::Vector3d(0.05, -0.05, 1.05)));
}

TEST(VisibleSurfaces, CornerLampSeesOnlyThePartitionFronts) {
  SceneRenderer renderer(loadSceneFile(shippedScenesDirectory() + "/corner_lamp.yaml"));
  const auto model = StereoCameraModel::reference();
  VisibleSurfaceOptions options;
  options.resolution_m = 0.05;
  const VoxelSet voxels = computeVisibleSurfaceVoxels(&renderer, model, options);
  ASSERT_GT(voxels.size(), 100u);
  const Eigen::Vector3d corner(3.0, 0.0, 0.0);
  const Eigen::Vector3d left_normal = Eigen::Vector3d(-1, 1, 0).normalized();
  const Eigen::Vector3d right_normal = Eigen::Vector3d(-1, -1, 0).normalized();
  const double half_diagonal = options.resolution_m * std::sqrt(3.0) / 2.0;
  for (const auto& key : voxels.keys) {
    const Eigen::Vector3d c = voxels.centre(key);
    const double distance =
        std::min(std::abs(left_normal.dot(c - corner)), std::abs(right_normal.dot(c - corner)));
    EXPECT_LE(distance, half_diagonal + 1e-9) << c.transpose();
  }
  // The visible part of the two partitions: ~1.8 m x ~1.1 m each side at most;
  // its voxel count at 5 cm is a few thousand, not the whole room.
  EXPECT_LT(voxels.size(), 6000u);
  EXPECT_TRUE(voxels.containsPoint(Eigen::Vector3d(3.0 + 0.32, 0.32 + 0.001, 1.01)));
  // A static camera sees each voxel from where it stands: the first range is
  // the voxel's distance from the camera, to within the voxel's half diagonal.
  ASSERT_EQ(voxels.first_range_m.size(), voxels.size());
  const Eigen::Vector3d camera = renderer.scene().trajectory.worldFromCamera(0.0).translation();
  for (size_t i = 0; i < voxels.size(); ++i) {
    EXPECT_NEAR(voxels.first_range_m[i], (voxels.centre(voxels.keys[i]) - camera).norm(),
                half_diagonal + 1e-6)
        << voxels.centre(voxels.keys[i]).transpose();
  }
}

TEST(VisibleSurfaces, ShedDriveSeesObstacleFrontsNotTheirInsides) {
  SceneRenderer renderer(loadSceneFile(shippedScenesDirectory() + "/shed_drive.yaml"));
  const auto model = StereoCameraModel::reference(320, 240);
  VisibleSurfaceOptions options;
  options.resolution_m = 0.1;
  const VoxelSet voxels = computeVisibleSurfaceVoxels(&renderer, model, options);
  // crate_a spans x 8.5..9.5, y 1..2, z 0..1; the drive ends at x = 9.1 on y = 0.
  bool front_seen = false;
  for (int k = 84; k <= 85; ++k) {
    front_seen = front_seen || voxels.contains(Eigen::Vector3i(k, 15, 5));
  }
  EXPECT_TRUE(front_seen);
  EXPECT_FALSE(voxels.containsPoint(Eigen::Vector3d(9.0, 1.5, 0.5)));   // inside the crate
  EXPECT_FALSE(voxels.containsPoint(Eigen::Vector3d(9.55, 1.5, 0.5)));  // behind it
  // Beyond max range: the facade 28 m ahead of the start is never within 15 m.
  EXPECT_FALSE(voxels.containsPoint(Eigen::Vector3d(28.0 - 0.05, 0.0, 3.0)));
}

}  // namespace
}  // namespace hdr_stereo::sim
