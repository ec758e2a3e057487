// camera_node with the sim backend on simulated time: images, camera infos,
// exposure info and the ground-truth pose come with one stamp per frame, one
// frame period apart in /clock time, and tf holds world -> camera at each.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <hdr_stereo/ExposureInfo.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <map>
#include <set>

#include "ros_wait.h"

namespace {

struct Recorder {
  std::vector<ros::Time> left, right, rect;
  std::vector<sensor_msgs::CameraInfo> left_info;
  std::vector<hdr_stereo::ExposureInfo> exposure;
  std::vector<ros::Time> clock;
};

TEST(CameraNodeSim, PublishesStampedFramesPoseAndClock) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double rate = pnh.param("frame_rate", 25.0);
  const int frames = pnh.param("frames", 50);
  const std::string world = pnh.param<std::string>("world_frame", "world");
  const std::string camera = pnh.param<std::string>("camera_frame", "stereo_optical");
  Recorder r;
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  auto s1 = nh.subscribe<sensor_msgs::Image>("left/image_raw", 100,
                                             [&](const sensor_msgs::ImageConstPtr& m) {
                                               r.left.push_back(m->header.stamp);
                                               EXPECT_EQ(m->encoding, "mono8");
                                             });
  auto s2 = nh.subscribe<sensor_msgs::Image>(
      "right/image_raw", 100,
      [&](const sensor_msgs::ImageConstPtr& m) { r.right.push_back(m->header.stamp); });
  auto s3 = nh.subscribe<sensor_msgs::Image>(
      "left/image_rect", 100,
      [&](const sensor_msgs::ImageConstPtr& m) { r.rect.push_back(m->header.stamp); });
  auto s4 = nh.subscribe<sensor_msgs::CameraInfo>(
      "left/camera_info", 100,
      [&](const sensor_msgs::CameraInfoConstPtr& m) { r.left_info.push_back(*m); });
  auto s5 = nh.subscribe<hdr_stereo::ExposureInfo>(
      "exposure_info", 100,
      [&](const hdr_stereo::ExposureInfoConstPtr& m) { r.exposure.push_back(*m); });
  auto s6 = nh.subscribe<rosgraph_msgs::Clock>(
      "/clock", 100, [&](const rosgraph_msgs::ClockConstPtr& m) { r.clock.push_back(m->clock); });

  hdr_stereo::test::spinUntil(
      [&] {
        return r.left.size() >= static_cast<size_t>(frames) && r.exposure.size() >= r.left.size() &&
               r.clock.size() >= static_cast<size_t>(frames);
      },
      30.0);
  ASSERT_GE(r.left.size(), static_cast<size_t>(frames));
  ASSERT_GE(r.clock.size(), static_cast<size_t>(frames));
  EXPECT_GT(r.left.front().toSec(), 0.0);

  // Consecutive frames are one frame period apart in simulated time (from the
  // first fully received frame on: a late subscriber may miss the first).
  for (size_t i = 1; i < r.left.size(); ++i) {
    EXPECT_NEAR((r.left[i] - r.left[i - 1]).toSec(), 1.0 / rate, 1e-6) << "frame " << i;
  }
  // /clock is the frame time.
  const std::set<ros::Time> clock(r.clock.begin(), r.clock.end());
  for (const auto& stamp : r.left) {
    if (stamp > r.clock.front()) {
      EXPECT_TRUE(clock.count(stamp)) << stamp;
    }
  }
  // Every other topic carries the same stamps.
  const std::set<ros::Time> right(r.right.begin(), r.right.end());
  const std::set<ros::Time> rect(r.rect.begin(), r.rect.end());
  std::map<ros::Time, hdr_stereo::ExposureInfo> exposure;
  for (const auto& e : r.exposure) exposure[e.header.stamp] = e;
  std::set<ros::Time> info;
  for (const auto& i : r.left_info) info.insert(i.header.stamp);
  // Skip the first frames: the subscriptions connect one by one.
  for (size_t i = 5; i + 1 < r.left.size(); ++i) {
    const auto& stamp = r.left[i];
    EXPECT_TRUE(right.count(stamp));
    EXPECT_TRUE(rect.count(stamp));
    EXPECT_TRUE(info.count(stamp));
    ASSERT_TRUE(exposure.count(stamp));
    const auto& e = exposure[stamp];
    EXPECT_GE(e.effective_setting, 0.0);
    EXPECT_LE(e.effective_setting, 100.0);
    EXPECT_GT(e.shutter_s, 0.0);
    EXPECT_LE(e.shutter_s, 1.0 / rate + 1e-9);
    EXPECT_LE(e.limit_min, e.limit_max);
    // The ground-truth pose at the frame's stamp.
    std::string error;
    EXPECT_TRUE(buffer.canTransform(world, camera, stamp, ros::Duration(0), &error)) << error;
  }
  EXPECT_EQ(r.left_info.front().header.frame_id, camera);
  EXPECT_GT(r.left_info.front().P[0], 0.0);
  for (const auto& e : r.exposure) {
    EXPECT_TRUE(e.mode == hdr_stereo::ExposureInfo::MODE_BRACKET ||
                e.mode == hdr_stereo::ExposureInfo::MODE_PROBE);
    EXPECT_LT(e.cycle_index, e.n_exposures);
    // A settled frame is exposed at its commanded setting (the simulator's truth).
    if (e.settled) {
      EXPECT_NEAR(e.effective_setting, e.commanded_setting, 1e-6);
    }
  }

  // dynamic_reconfigure: fixed mode at setting 30 takes over within the settle time.
  dynamic_reconfigure::Reconfigure reconfigure;
  dynamic_reconfigure::StrParameter mode;
  mode.name = "mode";
  mode.value = "fixed";
  dynamic_reconfigure::DoubleParameter setting;
  setting.name = "fixed_setting";
  setting.value = 30.0;
  reconfigure.request.config.strs.push_back(mode);
  reconfigure.request.config.doubles.push_back(setting);
  ASSERT_TRUE(ros::service::call("camera/set_parameters", reconfigure));
  const size_t before = r.exposure.size();
  const bool fixed = hdr_stereo::test::spinUntil(
      [&] {
        return std::any_of(r.exposure.begin() + before, r.exposure.end(), [](const auto& e) {
          return e.mode == hdr_stereo::ExposureInfo::MODE_FIXED && e.settled &&
                 std::abs(e.effective_setting - 30.0) < 1e-6;
        });
      },
      20.0);
  EXPECT_TRUE(fixed) << "no settled fixed-mode frame at setting 30 after reconfiguring";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_sim");
  return RUN_ALL_TESTS();
}
