// Trajectories: optical-frame convention, driving at speed, holding at the ends.
#include <gtest/gtest.h>

#include "hdr_stereo/sim/trajectory.h"

namespace hdr_stereo::sim {
namespace {

TEST(Trajectory, OpticalFrameLooksAlongTheHeading) {
  Waypoint w;
  w.position = Eigen::Vector3d(1, 2, 3);
  w.yaw_deg = 90.0;  // looking along world +y
  const Eigen::Isometry3d pose = opticalPose(w);
  EXPECT_TRUE(pose.linear().col(2).isApprox(Eigen::Vector3d::UnitY(), 1e-12));   // z forward
  EXPECT_TRUE(pose.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-12));   // x right
  EXPECT_TRUE(pose.linear().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // y down
  EXPECT_TRUE(pose.translation().isApprox(w.position));
}

TEST(Trajectory, PositivePitchLooksDown) {
  Waypoint w;
  w.pitch_deg = 30.0;
  EXPECT_LT(opticalPose(w).linear().col(2).z(), 0.0);
}

TEST(Trajectory, DrivesAtSpeedAfterTheHoldAndStopsAtTheEnd) {
  Waypoint a, b, c;
  b.position = Eigen::Vector3d(10, 0, 0);
  c.position = Eigen::Vector3d(10, 5, 0);
  c.yaw_deg = 90.0;
  b.yaw_deg = 90.0;
  const Trajectory trajectory({a, b, c}, 2.0, 1.0);
  EXPECT_DOUBLE_EQ(trajectory.length(), 15.0);
  EXPECT_DOUBLE_EQ(trajectory.duration(), 1.0 + 7.5);
  EXPECT_TRUE(trajectory.worldFromCamera(0.5).translation().isApprox(a.position));
  EXPECT_TRUE(trajectory.worldFromCamera(3.5).translation().isApprox(Eigen::Vector3d(5, 0, 0)));
  EXPECT_TRUE(trajectory.worldFromCamera(7.0).translation().isApprox(Eigen::Vector3d(10, 2, 0)));
  EXPECT_TRUE(trajectory.worldFromCamera(100.0).translation().isApprox(c.position));
  // Heading halfway through the first segment: halfway from 0 to 90 degrees.
  const Eigen::Vector3d forward = trajectory.worldFromCamera(3.5).linear().col(2);
  EXPECT_NEAR(std::atan2(forward.y(), forward.x()), M_PI / 4, 1e-9);
}

TEST(Trajectory, StaticPoseIsConstant) {
  Waypoint w;
  w.position = Eigen::Vector3d(0, 0, 1);
  const Trajectory trajectory({w}, 0.0);
  EXPECT_EQ(trajectory.duration(), 0.0);
  EXPECT_TRUE(trajectory.worldFromCamera(12.0).isApprox(opticalPose(w)));
}

}  // namespace
}  // namespace hdr_stereo::sim
