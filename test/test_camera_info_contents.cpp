// Checks that camera_node's camera infos describe the reference rectified rig
// in stereo_image_proc's convention and round-trip to the core stereo model.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "hdr_stereo/ros/camera_info_conversion.h"

namespace {

sensor_msgs::CameraInfoConstPtr waitFor(const std::string& topic) {
  return ros::topic::waitForMessage<sensor_msgs::CameraInfo>(topic, ros::Duration(10.0));
}

TEST(CameraNode, PublishesReferenceRigCameraInfo) {
  const auto left = waitFor("left/camera_info");
  const auto right = waitFor("right/camera_info");
  ASSERT_TRUE(left) << "no left/camera_info within 10 s";
  ASSERT_TRUE(right) << "no right/camera_info within 10 s";
  EXPECT_EQ(left->width, 640u);
  EXPECT_EQ(left->height, 480u);
  EXPECT_DOUBLE_EQ(left->P[3], 0.0);
  EXPECT_LT(right->P[3], 0.0);  // Tx = -fx * baseline
  const auto model = hdr_stereo_ros::fromCameraInfo(*left, *right);
  EXPECT_NEAR(model.baseline_m, 0.09, 1e-9);
  EXPECT_NEAR(model.fx, 8e-3 / 6e-6, 1e-6);
}

TEST(CameraInfoConversion, RejectsMismatchedSizes) {
  const auto model = hdr_stereo::StereoCameraModel::reference();
  auto left = hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kLeft, "f");
  auto right = hdr_stereo_ros::toCameraInfo(model, hdr_stereo_ros::Eye::kRight, "f");
  right.width = 320;
  EXPECT_THROW(hdr_stereo_ros::fromCameraInfo(left, right), std::invalid_argument);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_info_contents");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
