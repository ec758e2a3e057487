#include <gtest/gtest.h>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo {
namespace {

TEST(StereoCameraModel, ReferenceRigMatchesThePaper) {
  const auto model = StereoCameraModel::reference();
  EXPECT_EQ(model.width, 640);
  EXPECT_EQ(model.height, 480);
  EXPECT_NEAR(model.fx, 8e-3 / 6e-6, 1e-9);  // 1333.3 px
  EXPECT_DOUBLE_EQ(model.baseline_m, 0.09);
  EXPECT_TRUE(model.validate().empty());
}

TEST(StereoCameraModel, HalfResolutionHalvesFocalLength) {
  const auto full = StereoCameraModel::reference(640, 480);
  const auto half = StereoCameraModel::reference(320, 240);
  EXPECT_NEAR(half.fx, full.fx / 2.0, 1e-9);
}

TEST(StereoCameraModel, DepthAndDisparityAreInverse) {
  const auto model = StereoCameraModel::reference();
  for (double z : {1.0, 2.5, 10.0, 55.0}) {
    EXPECT_NEAR(model.depthFromDisparity(model.disparityFromDepth(z)), z, 1e-9);
  }
  EXPECT_NEAR(model.depthFromDisparity(64.0), model.fx * 0.09 / 64.0, 1e-12);
}

TEST(StereoCameraModel, ReprojectInvertsProject) {
  const auto model = StereoCameraModel::reference();
  const Eigen::Vector3d p(0.7, -0.4, 6.0);
  const Eigen::Vector2d uv = model.project(p);
  const Eigen::Vector3d back = model.reproject(uv.x(), uv.y(), model.disparityFromDepth(p.z()));
  EXPECT_NEAR((back - p).norm(), 0.0, 1e-9);
}

TEST(StereoCameraModel, ValidateNamesTheBadField) {
  auto model = StereoCameraModel::reference();
  model.baseline_m = -1.0;
  EXPECT_NE(model.validate().find("baseline"), std::string::npos);
  model = StereoCameraModel::reference();
  model.fx = 0.0;
  EXPECT_NE(model.validate().find("focal"), std::string::npos);
}

}  // namespace
}  // namespace hdr_stereo
