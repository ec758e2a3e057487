// mapper_node through ROS: a static tf pose world <- camera published here (the
// tf2_ros static_transform_publisher binary is not installed on every
// machine), a wall of points 5 m ahead of the camera in, and the map out.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <hdr_stereo/BoundingBoxQuery.h>
#include <hdr_stereo/MapStats.h>
#include <hdr_stereo/SaveMap.h>
#include <nav_msgs/OccupancyGrid.h>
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
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "child_process.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"
#include "ros_wait.h"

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
    diagnostics_sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 20, [this](const diagnostic_msgs::DiagnosticArrayConstPtr& array) {
          for (const auto& status : array->status) diagnostics_[status.name] = status;
        });
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("points2", 10);
    broadcaster_.sendTransform(cameraPose());
  }

  // Spins until `done` or `timeout_s`, calling `tick` every 100 ms while not done.
  bool spinUntil(
      const std::function<bool()>& done, double timeout_s,
      const std::function<void()>& tick = [] {}) {
    bool met = false;
    hdr_stereo::test::spinUntil(
        [&] {
          met = done();
          if (!met) tick();
          return met;
        },
        timeout_s, 0.1);
    return met;
  }

  ros::NodeHandle nh_;
  tf2_ros::StaticTransformBroadcaster broadcaster_;
  // The value of `key` in the last status `name` on /diagnostics ("" if none yet).
  std::string diagnostic(const std::string& name, const std::string& key) const {
    const auto it = diagnostics_.find(name);
    if (it == diagnostics_.end()) return "";
    for (const auto& kv : it->second.values) {
      if (kv.key == key) return kv.value;
    }
    return "";
  }
  double diagnosticNumber(const std::string& name, const std::string& key) const {
    const std::string value = diagnostic(name, key);
    return value.empty() ? -1.0 : std::stod(value);
  }

  ros::Subscriber stats_sub_, markers_sub_, centres_sub_, rosout_sub_, diagnostics_sub_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics_;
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

  // /diagnostics (once a second, as camera_node): the cloud without tf counted
  // as a tf timeout and a "tf" drop; clouds in and integrated with a rate and
  // a time per cloud. (The second node, /loaded/mapper, reports as "loaded/mapper: ...".)
  const std::uint64_t integrated_now = stats_->clouds_integrated;
  ASSERT_TRUE(spinUntil(
      [&] {
        return diagnosticNumber("mapper: clouds in", "tf timeouts") == 1.0 &&
               diagnosticNumber("mapper: integration", "clouds integrated") >=
                   static_cast<double>(integrated_now);
      },
      10.0))
      << "no mapper diagnostics with the tf timeout and the integrated clouds";
  EXPECT_EQ(diagnosticNumber("mapper: clouds in", "dropped: tf"), 1.0);
  EXPECT_EQ(diagnosticNumber("mapper: clouds in", "dropped: queue"), 0.0);
  EXPECT_GE(diagnosticNumber("mapper: clouds in", "clouds received"),
            static_cast<double>(integrated_now + 1));
  EXPECT_GT(diagnosticNumber("mapper: integration", "integration time, max [ms]"), 0.0);
  EXPECT_GE(diagnosticNumber("mapper: integration", "integration time, max [ms]"),
            diagnosticNumber("mapper: integration", "integration time, mean [ms]"));
  EXPECT_EQ(diagnosticNumber("mapper: integration", "queue capacity"), 5.0);
  EXPECT_GE(diagnosticNumber("mapper: integration", "queue depth, max"), 1.0);
  // Clouds at 10 Hz: the input rate says so (within what a loaded machine allows).
  ASSERT_TRUE(
      spinUntil([&] { return diagnosticNumber("mapper: clouds in", "input rate [Hz]") > 2.0; },
                10.0, [&] { cloud_pub_.publish(wallCloud("camera")); }))
      << "input rate " << diagnostic("mapper: clouds in", "input rate [Hz]");
  EXPECT_GT(diagnosticNumber("mapper: integration", "integration rate [Hz]"), 0.0);

  // save_map: .bt and .ot written, another extension and a relative path refused.
  hdr_stereo::SaveMap save;
  const std::string path = "/tmp/hdr_stereo_mapper_node_" + std::to_string(::getpid());
  save.request.path = path + ".bt";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  save.request.path = path + ".ot";
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  // octomap-tools (Debian's octomap-tools; on Noetic, ros-noetic-octomap) read
  // both files. convert_octree's rewrite of our .bt has exactly its nodes (the
  // .bt is already pruned: 7130 nodes before, 5906 after when this was measured), and
  // bt2vrml writes one box per occupied leaf.
  const auto run = hdr_stereo::test::runCaptured;
  const auto ours_bt = hdr_stereo::mapping::loadMap(path + ".bt");
  const auto ours_ot = hdr_stereo::mapping::loadMap(path + ".ot");
  auto [status, output] = run("convert_octree " + path + ".bt " + path + "_bt.ot");
  ASSERT_EQ(status, 0) << output;
  const auto converted_bt = hdr_stereo::mapping::loadMap(path + "_bt.ot");
  EXPECT_EQ(converted_bt->calcNumNodes(), ours_bt->calcNumNodes());
  EXPECT_EQ(hdr_stereo::mapping::occupiedVoxelKeys(*converted_bt),
            hdr_stereo::mapping::occupiedVoxelKeys(*ours_ot));
  std::tie(status, output) = run("convert_octree " + path + ".ot " + path + "_ot.ot");
  ASSERT_EQ(status, 0) << output;
  const auto converted_ot = hdr_stereo::mapping::loadMap(path + "_ot.ot");
  EXPECT_EQ(converted_ot->calcNumNodes(), ours_ot->calcNumNodes());
  EXPECT_EQ(hdr_stereo::mapping::occupiedVoxelKeys(*converted_ot),
            hdr_stereo::mapping::occupiedVoxelKeys(*ours_ot));
  std::tie(status, output) = run("bt2vrml " + path + ".bt");
  ASSERT_EQ(status, 0) << output;
  std::ifstream vrml(path + ".bt.wrl");
  ASSERT_TRUE(vrml.good()) << output;
  std::size_t boxes = 0;
  for (std::string line; std::getline(vrml, line);)
    boxes += line.find("Box {") != std::string::npos;
  EXPECT_EQ(boxes, hdr_stereo::mapping::occupiedCells(*ours_bt).size());
  EXPECT_GT(boxes, 10u);
  for (const char* suffix : {"_bt.ot", "_ot.ot", ".bt.wrl"}) std::remove((path + suffix).c_str());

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

// A node configured with octomap_server's names, fed on cloud_in: the names
// take effect, free cells and the projected map come out, the wall where it is.
TEST_F(MapperNodeTest, TakesOctomapServerNamesAndPublishesFreeCellsAndProjectedMap) {
  ros::Publisher cloud_in = nh_.advertise<sensor_msgs::PointCloud2>("octomap_names/cloud_in", 10);
  hdr_stereo::MapStatsConstPtr stats;
  visualization_msgs::MarkerArrayConstPtr free;
  nav_msgs::OccupancyGridConstPtr grid;
  ros::Subscriber stats_sub = nh_.subscribe<hdr_stereo::MapStats>(
      "octomap_names/map_stats", 10, [&](const hdr_stereo::MapStatsConstPtr& m) { stats = m; });
  ros::Subscriber free_sub = nh_.subscribe<visualization_msgs::MarkerArray>(
      "octomap_names/free_cells_vis_array", 1,
      [&](const visualization_msgs::MarkerArrayConstPtr& m) { free = m; });
  ros::Subscriber grid_sub = nh_.subscribe<nav_msgs::OccupancyGrid>(
      "octomap_names/projected_map", 1,
      [&](const nav_msgs::OccupancyGridConstPtr& m) { grid = m; });
  ASSERT_TRUE(spinUntil([&] { return stats && stats->clouds_integrated >= 1; }, 20.0,
                        [&] { cloud_in.publish(wallCloud("camera")); }))
      << "no map_stats for clouds on cloud_in";
  EXPECT_EQ(stats->header.frame_id, "world");  // frame_id
  EXPECT_DOUBLE_EQ(stats->resolution_m, 0.5);
  // sensor_model/max_range reached dynamic_reconfigure's ~max_range (not its default).
  double max_range = 0.0;
  EXPECT_TRUE(ros::param::get("octomap_names/mapper/max_range", max_range));
  EXPECT_DOUBLE_EQ(max_range, 20.0);
  ASSERT_TRUE(
      spinUntil([&] { return free && cubes(*free) > 0 && grid && !grid->data.empty(); }, 10.0))
      << "no free_cells_vis_array / projected_map";
  for (const auto& m : free->markers) EXPECT_EQ(m.ns, "free");
  EXPECT_EQ(grid->header.frame_id, "world");
  EXPECT_FLOAT_EQ(grid->info.resolution, 0.5f);
  std::size_t occupied = 0, free_cells = 0;
  for (std::uint32_t y = 0; y < grid->info.height; ++y) {
    for (std::uint32_t x = 0; x < grid->info.width; ++x) {
      const std::int8_t v = grid->data[y * grid->info.width + x];
      if (v == 100) {
        ++occupied;
        // The wall: world x 6 m, y 2 +- 1 m; a cell is 0.5 m.
        EXPECT_NEAR(grid->info.origin.position.x + (x + 0.5) * 0.5, 6.0, 0.5);
        EXPECT_NEAR(grid->info.origin.position.y + (y + 0.5) * 0.5, 2.0, 1.5);
      }
      free_cells += v == 0;
    }
  }
  EXPECT_GE(occupied, 3u);
  EXPECT_GT(free_cells, occupied);
}

// octomap_server's pointcloud_min_z crops the wall (world z 0 .. 1 m) to its
// upper half, latch false publishes unlatched, clear_bbx empties the map.
TEST_F(MapperNodeTest, CropsByHeightPublishesUnlatchedAndClearsABox) {
  ros::Publisher cloud = nh_.advertise<sensor_msgs::PointCloud2>("octomap_parity/points2", 10);
  sensor_msgs::PointCloud2ConstPtr centres;
  std::string latching;
  using Event = ros::MessageEvent<const sensor_msgs::PointCloud2>;
  ros::Subscriber centres_sub = nh_.subscribe<sensor_msgs::PointCloud2, const Event&>(
      "octomap_parity/octomap_point_cloud_centers", 1,
      boost::function<void(const Event&)>([&](const Event& event) {
        centres = event.getMessage();
        const auto header = event.getConnectionHeaderPtr();
        latching = header ? (*header)["latching"] : "(no connection header)";
      }));
  ASSERT_TRUE(spinUntil([&] { return centres && centres->width > 0; }, 20.0,
                        [&] { cloud.publish(wallCloud("camera")); }))
      << "no occupied centres from the cropped wall";
  EXPECT_EQ(latching, "0") << "~latch false: the map topics are not latched";
  const auto points = hdr_stereo_ros::fromPointCloud2(*centres);
  float min_z = 1e9f, max_z = -1e9f;
  for (const auto& p : points) {
    min_z = std::min(min_z, p.z());
    max_z = std::max(max_z, p.z());
  }
  // 0.25 m voxels: the kept points (z 0.5 .. 1] lie in the voxels centred at
  // 0.625, 0.875 and 1.125; without the crop, 0.125 and 0.375 too.
  EXPECT_GT(min_z, 0.5f);
  EXPECT_LT(max_z, 1.25f);

  hdr_stereo::BoundingBoxQuery clear;
  clear.request.min.x = clear.request.min.y = clear.request.min.z = -100.0;
  clear.request.max.x = clear.request.max.y = clear.request.max.z = 100.0;
  ASSERT_TRUE(ros::service::call("octomap_parity/clear_bbx", clear));
  centres.reset();
  EXPECT_TRUE(spinUntil([&] { return centres && centres->width == 0; }, 10.0))
      << "occupied centres left after clear_bbx over the whole map";
}

// Each octomap_server parameter the mapper does not implement, when set, is
// warned about by name at start (the ground would otherwise stay in the map
// unnoticed); the node runs on.
TEST(MapperNodeParameters, WarnsByNameOfEachOctomapServerParameterNotImplemented) {
  const auto [status, output] = hdr_stereo::test::runCaptured(
      "timeout -s INT 4 " HDR_STEREO_MAPPER_NODE
      " __name:=ignored_names _filter_ground:=true _base_frame_id:=base_link _latch:=false");
  EXPECT_EQ(status, 124) << "the node stopped by itself: " << output;
  EXPECT_NE(output.find("~filter_ground (octomap_server's) is not implemented"), std::string::npos)
      << output;
  EXPECT_NE(output.find("~base_frame_id (octomap_server's) is not implemented"), std::string::npos)
      << output;
  EXPECT_EQ(output.find("~latch"), std::string::npos) << "latch is implemented: " << output;
}

// Ours and octomap_server's name for one parameter both set: refused, naming both.
TEST(MapperNodeParameters, OursAndOctomapServersNameBothSetIsRefused) {
  const auto [status, output] = hdr_stereo::test::runCaptured(
      "timeout 30 " HDR_STEREO_MAPPER_NODE " __name:=both_names _world_frame:=a _frame_id:=b");
  EXPECT_EQ(status, 1) << output;
  EXPECT_NE(output.find("~world_frame"), std::string::npos) << output;
  EXPECT_NE(output.find("~frame_id"), std::string::npos) << output;
}

// A bad parameter stops the node at start, naming the parameter and its range.
TEST(MapperNodeParameters, BadParameterStopsTheNodeWithNameAndRange) {
  const auto [status, output] = hdr_stereo::test::runCaptured(
      "timeout 30 " HDR_STEREO_MAPPER_NODE " __name:=bad_params _resolution:=-1.0");
  EXPECT_EQ(status, 1) << output;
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
