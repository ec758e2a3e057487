// Recording and replaying a run: a bag with the topics camera_node publishes
// (images, camera infos, the pose on tf, /clock) is written here from the
// simulator core, then played with `rosbag play --clock` into stereo_node and
// mapper_node (started by the launch file from stereo.launch and mapper.launch,
// on simulated time), with the command README.md documents. The bag is
// written rather than recorded so that its frames, and so the map, do not
// depend on how fast this machine is.
#include <gtest/gtest.h>
#include <hdr_stereo/DisparityStats.h>
#include <hdr_stereo/MapStats.h>
#include <hdr_stereo/SaveMap.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <cv_bridge/cv_bridge.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "child_process.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/eval/ground_truth_comparison.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/visible_surfaces.h"

namespace {

using hdr_stereo::camera::SimStereoCamera;

constexpr double kClockStartS = 1.0;  // camera_node's ~clock_start
const char* const kFrameId = "stereo_optical";
const char* const kWorldFrame = "world";

struct Params {
  std::string scene = "shadow_obstacle";
  int frames = 40;
  int width = 320;
  int height = 240;
  double shutter_s = 0.005;
  double rate = 0.5;                                                 // rosbag play -r
  double resolution_m = 0.25;                                        // mapper.launch's default
  double max_range_m = hdr_stereo::mapping::kConstantModelMaxRange;  // mapper.launch's
  double min_valid_fraction = 0.0;
  double min_precision = 0.0;
  double min_frames_fraction = 0.0;
  // Play the bag through launch/replay.launch (which also starts stereo and
  // mapper) instead of rosbag play beside the .test file's nodes.
  bool replay_launch = false;
};

Params readParams() {
  ros::NodeHandle pnh("~");
  Params p;
  pnh.param("scene", p.scene, p.scene);
  pnh.param("replay_launch", p.replay_launch, p.replay_launch);
  pnh.param("frames", p.frames, p.frames);
  pnh.param("width", p.width, p.width);
  pnh.param("height", p.height, p.height);
  pnh.param("shutter", p.shutter_s, p.shutter_s);
  pnh.param("rate", p.rate, p.rate);
  pnh.param("resolution", p.resolution_m, p.resolution_m);
  pnh.param("max_range", p.max_range_m, p.max_range_m);
  pnh.param("min_valid_fraction", p.min_valid_fraction, p.min_valid_fraction);
  pnh.param("min_precision", p.min_precision, p.min_precision);
  pnh.param("min_frames_fraction", p.min_frames_fraction, p.min_frames_fraction);
  return p;
}

sensor_msgs::ImagePtr toImage(const cv::Mat& image, const std_msgs::Header& header) {
  return cv_bridge::CvImage(header, "mono8", image).toImageMsg();
}

// Writes `frames` frames of the scene as camera_node (sim backend,
// publish_clock, fixed exposure) would publish them; returns their stamps.
std::vector<ros::Time> writeBag(SimStereoCamera* camera, int frames, const std::string& path) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  const auto model = camera->model();
  std::vector<ros::Time> stamps;
  for (int i = 0; i < frames; ++i) {
    hdr_stereo::camera::StereoFrame frame;
    std::string error;
    if (!camera->grab(&frame, &error)) {
      ADD_FAILURE() << "sim grab: " << error;
      break;
    }
    const ros::Time stamp(frame.stamp_s + kClockStartS);
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = kFrameId;
    header.seq = static_cast<uint32_t>(frame.sequence);

    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    bag.write("/clock", stamp, clock);
    if (frame.world_from_camera) {
      geometry_msgs::TransformStamped pose = tf2::eigenToTransform(*frame.world_from_camera);
      pose.header.stamp = stamp;
      pose.header.frame_id = kWorldFrame;
      pose.child_frame_id = kFrameId;
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(pose);
      bag.write("/tf", stamp, tf);
    }
    bag.write("/left/image_rect", stamp, toImage(frame.left, header));
    bag.write("/right/image_rect", stamp, toImage(frame.right, header));
    for (auto eye : {hdr_stereo_ros::Eye::kLeft, hdr_stereo_ros::Eye::kRight}) {
      sensor_msgs::CameraInfo info = hdr_stereo_ros::toCameraInfo(model, eye, kFrameId);
      info.header = header;
      bag.write(eye == hdr_stereo_ros::Eye::kLeft ? "/left/camera_info" : "/right/camera_info",
                stamp, info);
    }
    stamps.push_back(stamp);
  }
  bag.close();
  return stamps;
}

// `rosbag play` as README.md documents it, started in the background.
pid_t startPlayback(const std::string& bag, double rate) {
  const std::string rate_arg = "--rate=" + std::to_string(rate);
  std::vector<std::string> args = {"rosbag", "play", "--clock", "--quiet",
                                   // Starts once stereo_node and mapper_node listen.
                                   "--wait-for-subscribers", rate_arg, bag, "--topics", "/tf",
                                   "/left/image_rect", "/right/image_rect", "/left/camera_info",
                                   "/right/camera_info", "/exposure_info"};
  return hdr_stereo::test::startProcess(args);
}

// `roslaunch hdr_stereo replay.launch` on this master, as README.md documents
// it; it keeps running after the bag (its mapper serves save_map).
pid_t startReplayLaunch(const std::string& bag, double rate) {
  std::vector<std::string> args = {"roslaunch",           "hdr_stereo",
                                   "replay.launch",       "bag:=" + bag,
                                   "image:=image_rect",   "rate:=" + std::to_string(rate),
                                   "save_directory:=/tmp"};
  return hdr_stereo::test::startProcess(args);
}

// Stops a roslaunch started here (SIGINT, as Ctrl-C) when the test ends.
struct LaunchGuard {
  pid_t pid = -1;
  ~LaunchGuard() {
    if (pid <= 0) return;
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
  }
};

class PipelineBagReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    params_ = readParams();
    char dir[] = "/tmp/hdr_stereo_bag_XXXXXX";
    ASSERT_NE(mkdtemp(dir), nullptr);
    dir_ = dir;
    disparity_sub_ = nh_.subscribe<hdr_stereo::DisparityStats>(
        "disparity_stats", 100, [this](const hdr_stereo::DisparityStatsConstPtr& s) {
          std::lock_guard<std::mutex> lock(mutex_);
          disparity_[s->header.stamp] = s;
        });
    map_sub_ = nh_.subscribe<hdr_stereo::MapStats>("map_stats", 100,
                                                   [this](const hdr_stereo::MapStatsConstPtr& s) {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     map_stats_ = s;
                                                   });
    spinner_.start();
  }

  void TearDown() override {
    spinner_.stop();
    if (!dir_.empty()) std::system(("rm -rf '" + dir_ + "'").c_str());
  }

  static bool waitFor(const std::function<bool()>& done, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      if (done()) return true;
      ros::WallDuration(0.02).sleep();
    }
    return done();
  }

  Params params_;
  std::string dir_;
  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{1};
  ros::Subscriber disparity_sub_, map_sub_;
  std::mutex mutex_;
  std::map<ros::Time, hdr_stereo::DisparityStatsConstPtr> disparity_;
  hdr_stereo::MapStatsConstPtr map_stats_;
};

TEST_F(PipelineBagReplayTest, ReplayedBagGivesDisparityAndAMapOfTheScene) {
  hdr_stereo::camera::SimStereoCameraOptions options;
  options.width = params_.width;
  options.height = params_.height;
  options.initial_exposure = {params_.shutter_s, 0.0};
  SimStereoCamera camera(hdr_stereo::sim::resolveScenePath(params_.scene), options);
  const std::string bag = dir_ + "/run.bag";
  const std::vector<ros::Time> stamps = writeBag(&camera, params_.frames, bag);
  ASSERT_EQ(stamps.size(), static_cast<size_t>(params_.frames));

  auto last_seen = [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    return disparity_.count(stamps.back()) > 0;
  };
  const double bag_s = (stamps.back() - stamps.front()).toSec();
  LaunchGuard launch;
  if (params_.replay_launch) {
    launch.pid = startReplayLaunch(bag, params_.rate);
    ASSERT_GT(launch.pid, 0);
    // The manager, the nodes, then bag_s / rate of playback.
    ASSERT_TRUE(waitFor(last_seen, 60.0 + bag_s / params_.rate))
        << "replay.launch: no disparity_stats of the bag's last frame";
  } else {
    const pid_t player = startPlayback(bag, params_.rate);
    ASSERT_GT(player, 0);
    int status = 0;
    // --wait-for-subscribers waits for the nodes to connect, then bag_s / rate.
    ASSERT_TRUE(waitFor([&] { return waitpid(player, &status, WNOHANG) == player; },
                        30.0 + bag_s / params_.rate))
        << "rosbag play did not finish";
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << "rosbag play failed, status " << status;
  }

  // The last frame's disparity, and then its cloud in the map, may still be on the way.
  waitFor(last_seen, 5.0);
  ros::Time last_stats;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_FALSE(disparity_.empty()) << "no disparity_stats from the replayed bag";
    last_stats = disparity_.rbegin()->first;
  }
  EXPECT_TRUE(waitFor(
      [&] {
        std::lock_guard<std::mutex> lock(mutex_);
        return map_stats_ && map_stats_->header.stamp >= last_stats;
      },
      10.0))
      << "mapper_node did not integrate the cloud of the last replayed frame";

  std::lock_guard<std::mutex> lock(mutex_);
  // Every stats message belongs to a frame of the bag: stamps survive the replay.
  size_t matched = 0;
  double min_fraction = 1.0, sum_fraction = 0.0;
  for (const auto& stamp : stamps) {
    const auto it = disparity_.find(stamp);
    if (it == disparity_.end()) continue;
    ++matched;
    EXPECT_EQ(it->second->total_count, static_cast<uint32_t>(params_.width * params_.height));
    min_fraction = std::min(min_fraction, it->second->valid_fraction);
    sum_fraction += it->second->valid_fraction;
  }
  EXPECT_EQ(matched, disparity_.size()) << "disparity_stats with stamps not in the bag";
  const double frames_fraction = static_cast<double>(matched) / stamps.size();
  std::printf("bag replay: %zu of %zu frames matched, valid fraction min %.3f mean %.3f\n", matched,
              stamps.size(), min_fraction, matched ? sum_fraction / matched : 0.0);
  EXPECT_GE(frames_fraction, params_.min_frames_fraction);
  EXPECT_GE(min_fraction, params_.min_valid_fraction);

  ASSERT_TRUE(map_stats_);
  EXPECT_GT(map_stats_->occupied_voxels, 0u);
  EXPECT_EQ(map_stats_->clouds_dropped, 0u) << "clouds without tf: the bag's /tf not used";
  EXPECT_DOUBLE_EQ(map_stats_->resolution_m, params_.resolution_m);

  hdr_stereo::SaveMap save;
  save.request.path = dir_ + "/map.bt";
  ASSERT_TRUE(ros::service::call("save_map", save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  const auto tree = hdr_stereo::mapping::loadMap(save.request.path);
  ASSERT_TRUE(tree);

  // The trajectory's visible surfaces are a superset of those seen from the
  // poses in the bag, so this bounds precision (not recall) correctly.
  hdr_stereo::sim::VisibleSurfaceOptions truth;
  truth.resolution_m = params_.resolution_m;
  truth.max_range_m = params_.max_range_m;
  const auto reference =
      hdr_stereo::sim::computeVisibleSurfaceVoxels(&camera.renderer(), camera.model(), truth);
  const auto comparison = hdr_stereo::eval::compareWithReference(*tree, reference, 1);
  std::printf(
      "bag replay map: %llu occupied voxels (map_stats), %zu in the saved map, precision %.3f "
      "against %zu visible-surface voxels\n",
      static_cast<unsigned long long>(map_stats_->occupied_voxels), comparison.map_voxels,
      comparison.precision, comparison.reference_voxels);
  EXPECT_GT(comparison.map_voxels, 0u);
  EXPECT_GE(comparison.precision, params_.min_precision);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pipeline_bag_replay");
  return RUN_ALL_TESTS();
}
