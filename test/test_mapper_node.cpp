// mapper_node through ROS: a static tf pose world <- camera published here (the
// tf2_ros static_transform_publisher binary is not installed on every
// machine), a wall of points 5 m ahead of the camera in, and the map out.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <hdr_stereo/MapStats.h>
#include <hdr_stereo/SaveMap.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace {

// The camera 1 m ahead, 2 m left and 0.5 m above the world origin, optical
// axis (z) along world x, image x along world -y, image y along world -z.
geometry_msgs::TransformStamped cameraPose() {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = "world";
  t.child_frame_id = "camera";
  t.transform.translation.x = 1.0;
  t.transform.translation.y = 2.0;
  t.transform.translation.z = 0.5;
  // Rotation matrix [[0,0,1],[-1,0,0],[0,-1,0]] as a quaternion.
  t.transform.rotation.w = 0.5;
  t.transform.rotation.x = -0.5;
  t.transform.rotation.y = 0.5;
  t.transform.rotation.z = -0.5;
  return t;
}

// A 2 m x 1 m wall 5 m ahead of the camera, plus unknown (NaN) points.
sensor_msgs::PointCloud2 wallCloud(const std::string& frame) {
  std::vector<Eigen::Vector3f> points;
  for (float x = -1.0f; x < 1.0f; x += 0.02f) {
    for (float y = -0.5f; y < 0.5f; y += 0.02f) points.emplace_back(x, y, 5.0f);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 10; ++i) points.emplace_back(nan, nan, nan);
  return hdr_stereo_ros::toPointCloud2(points, frame, ros::Time::now());
}

class MapperNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    stats_sub_ = nh_.subscribe<hdr_stereo::MapStats>(
        "map_stats", 10, [this](const hdr_stereo::MapStatsConstPtr& s) { stats_ = s; });
    markers_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>(
        "occupied_cells_vis_array", 1,
        [this](const visualization_msgs::MarkerArrayConstPtr& m) { markers_ = m; });
    centres_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>(
        "octomap_point_cloud_centers", 1,
        [this](const sensor_msgs::PointCloud2ConstPtr& c) { centres_ = c; });
    rosout_sub_ = nh_.subscribe<rosgraph_msgs::Log>(
        "/rosout", 100, [this](const rosgraph_msgs::LogConstPtr& log) {
          if (log->name == "/mapper" && log->level == rosgraph_msgs::Log::WARN) {
            warnings_.push_back(log->msg);
          }
        });
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points2", 10);
    broadcaster_.sendTransform(cameraPose());
  }

  // Spins until `done` or `timeout_s`, calling `tick` every 100 ms.
  bool spinUntil(
      const std::function<bool()>& done, double timeout_s,
      const std::function<void()>& tick = [] {}) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      tick();
      ros::WallDuration(0.1).sleep();
      ros::spinOnce();
      if (done()) return true;
    }
    return false;
  }

  ros::NodeHandle nh_;
  tf2_ros::StaticTransformBroadcaster broadcaster_;
  ros::Subscriber stats_sub_, markers_sub_, centres_sub_, rosout_sub_;
  ros::Publisher cloud_pub_;
  hdr_stereo::MapStatsConstPtr stats_;
  visualization_msgs::MarkerArrayConstPtr markers_;
  sensor_msgs::PointCloud2ConstPtr centres_;
  std::vector<std::string> warnings_;
};

std::size_t cubes(const visualization_msgs::MarkerArray& markers) {
  std::size_t n = 0;
  for (const auto& m : markers.markers) n += m.points.size();
  return n;
}

TEST_F(MapperNodeTest, MapsCloudsThroughTfAndDropsCloudsWithoutTf) {
  // Clouds in: stats come per cloud.
  ASSERT_TRUE(spinUntil([&] { return stats_ && stats_->clouds_integrated >= 2; }, 20.0,
                        [&] { cloud_pub_.publish(wallCloud("camera")); }))
      << "no map_stats for clouds in frame camera";
  EXPECT_EQ(stats_->header.frame_id, "world");
  EXPECT_DOUBLE_EQ(stats_->resolution_m, 0.25);
  EXPECT_GT(stats_->occupied_voxels, 20u);
  EXPECT_GT(stats_->free_voxels, stats_->occupied_voxels);
  EXPECT_GT(stats_->hit_voxels_last_cloud, 20u);
  const std::uint64_t wall_points = wallCloud("camera").width - 10;
  EXPECT_EQ(stats_->points_integrated % wall_points, 0u);  // NaN points are not counted
  EXPECT_EQ(stats_->clouds_dropped, 0u);

  // Markers and centres out, at the rate, in the world frame, where the wall is:
  // 5 m along the optical axis = world x 1 + 5 = 6 m.
  ASSERT_TRUE(spinUntil([&] { return markers_ && cubes(*markers_) > 0 && centres_; }, 10.0));
  std::size_t cube_count = 0;
  for (const auto& marker : markers_->markers) {
    EXPECT_EQ(marker.header.frame_id, "world");
    EXPECT_EQ(marker.type, visualization_msgs::Marker::CUBE_LIST);
    ASSERT_EQ(marker.points.size(), marker.colors.size());
    for (const auto& p : marker.points) {
      EXPECT_NEAR(p.x, 6.0, 0.3);
      EXPECT_NEAR(p.y, 2.0, 1.3);
      EXPECT_NEAR(p.z, 0.5, 0.8);
      ++cube_count;
    }
  }
  EXPECT_GT(cube_count, 10u);
  EXPECT_EQ(centres_->header.frame_id, "world");
  EXPECT_EQ(centres_->width, cube_count);

  // A cloud in a frame nobody publishes: dropped with a warning, no crash.
  const std::uint64_t integrated = stats_->clouds_integrated;
  cloud_pub_.publish(wallCloud("no_such_frame"));
  ASSERT_TRUE(spinUntil(
      [&] {
        for (const auto& w : warnings_) {
          if (w.find("no_such_frame") != std::string::npos) return true;
        }
        return false;
      },
      10.0))
      << "no warning about the cloud without tf";
  // The node is alive and counts the drop in the next stats.
  const std::uint64_t before = stats_->clouds_integrated;
  ASSERT_TRUE(spinUntil([&] { return stats_->clouds_integrated > before; }, 10.0,
                        [&] { cloud_pub_.publish(wallCloud("camera")); }));
  EXPECT_EQ(stats_->clouds_dropped, 1u);
  EXPECT_GT(stats_->clouds_integrated, integrated);

  // save_map: .bt and .ot written, another extension and a relative path refused.
  hdr_stereo::SaveMap save;
  const std::string path = "/tmp/hdr_stereo_mapper_node_" + std::to_string(::getpid());
  save.request.path = path + ".bt";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  save.request.path = path + ".ot";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  save.request.path = path + ".pcd";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_FALSE(save.response.success);
  EXPECT_NE(save.response.message.find(".bt"), std::string::npos) << save.response.message;
  save.request.path = "relative_map.bt";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_FALSE(save.response.success);
  EXPECT_NE(save.response.message.find("not absolute"), std::string::npos) << save.response.message;
  std::remove((path + ".bt").c_str());
  std::remove((path + ".ot").c_str());

  // reset empties the map.
  std_srvs::Empty empty;
  ASSERT_TRUE(ros::service::call("reset", empty));
  ASSERT_TRUE(spinUntil([&] { return stats_->clouds_integrated == 0; }, 5.0));
  EXPECT_EQ(stats_->occupied_voxels + stats_->free_voxels, 0u);
  ASSERT_TRUE(spinUntil([&] { return cubes(*markers_) == 0; }, 5.0));
}

TEST_F(MapperNodeTest, LoadsMapFileAtStart) {
  visualization_msgs::MarkerArrayConstPtr loaded;
  ros::Subscriber sub = nh_.subscribe<visualization_msgs::MarkerArray>(
      "loaded/occupied_cells_vis_array", 1,
      [&](const visualization_msgs::MarkerArrayConstPtr& m) { loaded = m; });
  ASSERT_TRUE(spinUntil([&] { return loaded && cubes(*loaded) > 0; }, 10.0));
  // The fixture: a 1 m x 1 m wall of 25 cm voxels at x = 3.0-3.25 m.
  EXPECT_EQ(cubes(*loaded), 16u);
  for (const auto& marker : loaded->markers) {
    for (const auto& p : marker.points) EXPECT_NEAR(p.x, 3.125, 1e-6);
  }
}

// A bad parameter stops the node at start, naming the parameter and its range.
TEST(MapperNodeParameters, BadParameterStopsTheNodeWithNameAndRange) {
  FILE* node = ::popen(
      "timeout 30 " HDR_STEREO_MAPPER_NODE " __name:=bad_params _resolution:=-1.0 2>&1", "r");
  ASSERT_NE(node, nullptr);
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), node) != nullptr) output += buffer;
  const int status = ::pclose(node);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("~resolution"), std::string::npos) << output;
  EXPECT_NE(output.find("[0.01, 10]"), std::string::npos) << output;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_mapper_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
