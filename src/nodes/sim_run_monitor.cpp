// sim_run_monitor: ends a run of the pipeline on the simulator and reports it.
// It follows the run on simulated time and accounts for every frame (published
// by the camera, matched by stereo_node, integrated by mapper_node; the rest are
// drops), writing a progress line to <output_dir>/progress.txt every second.
// When the scene's trajectory is over and the pipeline has drained past its end,
// it has mapper_node save the map, draws the map from above with the vehicle
// path, compares it with the simulator's ground truth (surfaces a perfect
// sensor would have seen), writes summary.md and run.yaml, then exits; with
// ~end_launch it ends the roslaunch run as Ctrl-C would (launch_end.h).
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2_ros/transform_listener.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "hdr_stereo/DisparityStats.h"
#include "hdr_stereo/ExposureInfo.h"
#include "hdr_stereo/ExposureLimits.h"
#include "hdr_stereo/MapStats.h"
#include "hdr_stereo/SaveMap.h"
#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/common/frame_accounting.h"
#include "hdr_stereo/eval/ground_truth_comparison.h"
#include "hdr_stereo/eval/run_summary.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/launch_end.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"
#include "hdr_stereo/sim/visible_surfaces.h"

namespace {

// How long the end waits (wall time) for frames still in the pipeline.
constexpr double kDrainTimeoutS = 5.0;

class SimRunMonitor {
 public:
  SimRunMonitor() : pnh_("~"), tf_listener_(tf_buffer_) {
    // Listen before anything slow, so that the first frames are counted too.
    exposure_sub_ = nh_.subscribe("exposure_info", 500, &SimRunMonitor::onExposure, this);
    map_stats_sub_ = nh_.subscribe("map_stats", 500, &SimRunMonitor::onMapStats, this);
    disparity_stats_sub_ =
        nh_.subscribe("disparity_stats", 500, &SimRunMonitor::onDisparityStats, this);
    scene_ = pnh_.param<std::string>("scene", "shed_drive");
    const std::string path = hdr_stereo::sim::resolveScenePath(scene_);
    renderer_ =
        std::make_unique<hdr_stereo::sim::SceneRenderer>(hdr_stereo::sim::loadSceneFile(path));
    const double trajectory_s = renderer_->scene().trajectory.duration();
    duration_s_ = hdr_stereo_ros::boundedParam(
        pnh_, "duration", trajectory_s > 0.0 ? trajectory_s : 10.0, 0.1, 3600.0,
        "s of scene time (default: the scene's trajectory)");
    clock_start_s_ = hdr_stereo_ros::boundedParam(pnh_, "clock_start", 1.0, 0.0, 1e9, "s");
    namespace ranges = hdr_stereo::mapping::ranges;
    resolution_m_ = hdr_stereo_ros::boundedParam(pnh_, "resolution", 0.25, ranges::kResolution.min,
                                                 ranges::kResolution.max, "m");
    max_range_m_ =
        hdr_stereo_ros::boundedParam(pnh_, "max_range", hdr_stereo::mapping::kConstantModelMaxRange,
                                     0.1, ranges::kMaxRange.max, "m");
    top_view_min_z_ =
        hdr_stereo_ros::boundedParam(pnh_, "top_view_min_z", 0.25, -100.0, 100.0, "m");
    top_view_max_z_ = hdr_stereo_ros::boundedParam(pnh_, "top_view_max_z", 2.5, -100.0, 100.0, "m");
    output_dir_ = pnh_.param<std::string>("output_dir", "results/run");
    mode_ = pnh_.param<std::string>("mode", "");
    // Only a bracket has settings chosen by `limits`; the other modes ignore it.
    if (mode_ == "bracket") limits_ = pnh_.param<std::string>("limits", "");
    world_frame_ = pnh_.param<std::string>("world_frame", "world");
    camera_frame_ = pnh_.param<std::string>("camera_frame", "stereo_optical");
    end_launch_ = hdr_stereo_ros::typedParam(pnh_, "end_launch", false);
    if (std::system(("mkdir -p '" + output_dir_ + "'").c_str()) != 0) {
      throw hdr_stereo_ros::ParameterError("parameter ~output_dir: cannot create " + output_dir_);
    }

    limits_sub_ = nh_.subscribe("exposure_limits", 10, &SimRunMonitor::onLimits, this);
    left_info_sub_ = nh_.subscribe("left/camera_info", 1, &SimRunMonitor::onLeftInfo, this);
    right_info_sub_ = nh_.subscribe("right/camera_info", 1, &SimRunMonitor::onRightInfo, this);
    save_client_ = nh_.serviceClient<hdr_stereo::SaveMap>("save_map");
    // Wall time: the end must come even if the camera (and so /clock) stalls.
    timer_ = nh_.createWallTimer(ros::WallDuration(0.2), &SimRunMonitor::onTimer, this);
    ROS_INFO("sim_run_monitor: %s, run ends at %.1f s of scene time; results in %s", scene_.c_str(),
             duration_s_, output_dir_.c_str());
  }

 private:
  double sceneTime(const ros::Time& stamp) const { return stamp.toSec() - clock_start_s_; }

  void onExposure(const hdr_stereo::ExposureInfo& info) {
    const double t = sceneTime(info.header.stamp);
    if (!first_frame_wall_) first_frame_wall_ = ros::WallTime::now();
    accounting_.onPublished(t);
  }
  void onMapStats(const hdr_stereo::MapStats& stats) {
    map_stats_ = stats;
    if (!stats.sensor_model.empty()) {
      sensor_model_ = stats.sensor_model;
      max_range_sum_m_ += stats.max_range_m;
      ++max_range_clouds_;
    }
    accounting_.onIntegrated(sceneTime(stats.header.stamp));
  }
  void onDisparityStats(const hdr_stereo::DisparityStats& stats) {
    const double t = sceneTime(stats.header.stamp);
    accounting_.onMatched(t);
    if (t > duration_s_) return;
    ++frames_matched_;
    valid_fraction_sum_ += stats.valid_fraction;
    processing_time_sum_s_ += stats.processing_time_s;
  }
  void onLimits(const hdr_stereo::ExposureLimits& limits) {
    ++probes_;
    last_limits_ = limits;
  }
  void onLeftInfo(const sensor_msgs::CameraInfo& info) { left_info_ = info; }
  void onRightInfo(const sensor_msgs::CameraInfo& info) { right_info_ = info; }

  void onTimer(const ros::WallTimerEvent&) {
    const double scene_time = sceneTime(ros::Time::now());
    try {
      const auto pose = tf_buffer_.lookupTransform(world_frame_, camera_frame_, ros::Time(0));
      const auto& t = pose.transform.translation;
      if (path_.empty() || (path_.back() - Eigen::Vector3d(t.x, t.y, t.z)).norm() > 0.05) {
        path_.emplace_back(t.x, t.y, t.z);
      }
    } catch (const tf2::TransformException&) {
      // No pose yet: the camera has not published its first frame.
    }
    if (finished_) return;
    const ros::WallTime now = ros::WallTime::now();
    if ((now - last_progress_).toSec() >= 1.0) {
      last_progress_ = now;
      writeProgress(std::min(scene_time, duration_s_));
    }
    if (scene_time < duration_s_) return;
    // The drive is over: let the frames up to its end through the pipeline.
    if (!end_wall_) end_wall_ = now;
    if (!accounting_.drainedPast(duration_s_) && (now - *end_wall_).toSec() < kDrainTimeoutS) {
      return;
    }
    finished_ = true;
    writeProgress(duration_s_);
    finish();
    if (end_launch_ && !hdr_stereo_ros::endParentLaunch()) {
      ROS_INFO(
          "sim_run_monitor: run over; not started by roslaunch, so the other nodes keep running");
    }
    ros::shutdown();
  }

  void writeProgress(double scene_time) {
    const auto counts = accounting_.countsUpTo(scene_time);
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "scene time " << std::max(0.0, scene_time)
         << " / " << duration_s_ << " s, frames published " << counts.published << ", matched "
         << counts.matched << ", integrated " << counts.integrated << ", dropped "
         << counts.dropped();
    try {
      hdr_stereo::writeFileAtomically(output_dir_ + "/progress.txt", line.str() + "\n");
    } catch (const hdr_stereo::AtomicFileError& error) {
      ROS_WARN_THROTTLE(10.0, "sim_run_monitor: progress not written: %s", error.what());
    }
  }

  void finish() {
    hdr_stereo::eval::RunSummary run;
    run.scene = scene_;
    run.mode = mode_;
    run.limits = limits_;
    run.scene_time_s = duration_s_;
    run.wall_time_s = first_frame_wall_ ? (ros::WallTime::now() - *first_frame_wall_).toSec() : 0.0;
    run.frames = accounting_.countsUpTo(duration_s_);
    run.mean_valid_fraction = frames_matched_ ? valid_fraction_sum_ / frames_matched_ : 0.0;
    run.mean_matching_time_ms =
        frames_matched_ ? 1e3 * processing_time_sum_s_ / frames_matched_ : 0.0;
    run.limit_probes = probes_;
    run.limit_min = last_limits_.limit_min;
    run.limit_max = last_limits_.limit_max;
    run.resolution_m = map_stats_.resolution_m;
    run.occupied_voxels = map_stats_.occupied_voxels;
    run.free_voxels = map_stats_.free_voxels;
    run.sensor_model = sensor_model_;
    run.mapper_max_range_m = max_range_clouds_ ? max_range_sum_m_ / max_range_clouds_ : 0.0;
    run.path = path_;

    const std::string map_path = output_dir_ + "/map.bt";
    hdr_stereo::SaveMap save;
    save.request.path = map_path;
    if (!save_client_.waitForExistence(ros::Duration(10.0)) || !save_client_.call(save) ||
        !save.response.success) {
      run.error =
          "map not saved: " + (save.response.message.empty() ? std::string("no save_map service")
                                                             : save.response.message);
      ROS_ERROR("sim_run_monitor: %s", run.error.c_str());
    } else {
      run.map_path = map_path;
      summarizeMap(map_path, &run);
    }

    std::ostringstream summary;
    summary << std::fixed << std::setprecision(3);
    summary << "# hdr_stereo run: " << scene_
            << (mode_.empty() ? "" : ", mode " + hdr_stereo::eval::runLabel(run)) << "\n\n"
            << "- scene time: " << run.scene_time_s << " s (wall " << run.wall_time_s << " s)\n"
            << "- frames published " << run.frames.published << ", matched " << run.frames.matched
            << ", integrated " << run.frames.integrated << ", dropped " << run.frames.dropped()
            << " (" << run.frames.droppedByStereo() << " by stereo, "
            << run.frames.droppedByMapper() << " by the mapper)\n"
            << "- mean valid fraction " << run.mean_valid_fraction << ", mean matching time "
            << run.mean_matching_time_ms << " ms\n"
            << "- limit probes: " << run.limit_probes << ", last limits [" << run.limit_min << ", "
            << run.limit_max << "]\n"
            << "- voxel fill (occupied voxels at " << run.resolution_m
            << " m): " << run.occupied_voxels << ", free voxels " << run.free_voxels << "\n"
            << "- mapper: sensor model " << (run.sensor_model.empty() ? "-" : run.sensor_model)
            << ", max range " << run.mapper_max_range_m << " m (mean over the clouds)\n";
    if (!run.map_path.empty()) {
      summary << "- map: " << run.map_path << ", top view: " << output_dir_ << "/map_top.png\n";
    }
    if (run.compared_with_truth) {
      summary << "- against ground truth (" << run.reference_voxels
              << " voxels a perfect sensor sees, tolerance 1 voxel): precision " << run.precision
              << ", recall " << run.recall << "; " << run.beyond_truth_voxels
              << " voxels farther than the truth's range from the path, not judged\n";
    }
    if (!run.error.empty()) summary << "- incomplete: " << run.error << "\n";
    std::ofstream(output_dir_ + "/summary.md") << summary.str();
    // Last: its presence says the run is over (scripts/run_demo waits for it).
    hdr_stereo::eval::writeRunSummary(run, output_dir_ + "/run.yaml");
    ROS_INFO_STREAM("sim_run_monitor: run finished\n" << summary.str());
  }

  void summarizeMap(const std::string& map_path, hdr_stereo::eval::RunSummary* run) {
    const auto tree = hdr_stereo::mapping::loadMap(map_path);
    hdr_stereo::mapping::TopViewOptions view;
    view.path = path_;
    // Between ground and roof: what a vehicle would hit (the paper's Fig. 7).
    view.min_z = top_view_min_z_;
    view.max_z = top_view_max_z_;
    view.title = scene_ + (mode_.empty() ? "" : ", " + hdr_stereo::eval::runLabel(*run)) +
                 cv::format(": occupied voxels %.2f-%.2f m high, vehicle path in black", view.min_z,
                            view.max_z);
    if (!left_info_ || !right_info_) {
      cv::imwrite(output_dir_ + "/map_top.png", hdr_stereo::mapping::renderTopView(*tree, view));
      run->error = "no camera_info seen, map not compared with the ground truth";
      return;
    }
    hdr_stereo::sim::VisibleSurfaceOptions truth;
    truth.resolution_m = resolution_m_;
    truth.max_range_m = max_range_m_;
    const auto model = hdr_stereo_ros::fromCameraInfo(*left_info_, *right_info_);
    const auto voxels = hdr_stereo::sim::computeVisibleSurfaceVoxels(renderer_.get(), model, truth);
    std::vector<Eigen::Vector3d> centres;
    for (const auto& key : voxels.keys) centres.push_back(voxels.centre(key));
    // Voxels hit from beyond the truth's range of the path are not judged.
    const hdr_stereo::eval::ReferenceReach reach{path_, max_range_m_};
    const auto comparison = hdr_stereo::eval::compareWithReference(*tree, centres, 1, reach);
    // The truth beside the map (demo_report draws its outline), and the top
    // view with it: the voxels off the truth in their own colour.
    octomap::OcTree truth_tree(resolution_m_);
    for (const auto& c : centres)
      truth_tree.updateNode(octomap::point3d(c.x(), c.y(), c.z()), true);
    hdr_stereo::mapping::saveMap(truth_tree, output_dir_ + "/truth.bt");
    view.truth = centres;
    cv::imwrite(output_dir_ + "/map_top.png", hdr_stereo::mapping::renderTopView(*tree, view));
    run->compared_with_truth = true;
    run->reference_voxels = comparison.reference_voxels;
    run->precision = comparison.precision;
    run->beyond_truth_voxels = comparison.beyond_reach_voxels;
    run->recall = comparison.recall;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<hdr_stereo::sim::SceneRenderer> renderer_;
  std::string scene_, output_dir_, mode_, limits_, world_frame_, camera_frame_;
  bool end_launch_ = false;  // end the roslaunch run when the run is over
  double top_view_min_z_ = 0.25, top_view_max_z_ = 2.5;
  double duration_s_ = 0.0, clock_start_s_ = 1.0, resolution_m_ = 0.25,
         max_range_m_ = hdr_stereo::mapping::kConstantModelMaxRange;
  ros::Subscriber exposure_sub_, map_stats_sub_, disparity_stats_sub_, limits_sub_, left_info_sub_,
      right_info_sub_;
  ros::ServiceClient save_client_;
  ros::WallTimer timer_;
  hdr_stereo::FrameAccounting accounting_;
  std::optional<ros::WallTime> first_frame_wall_, end_wall_;
  ros::WallTime last_progress_;
  hdr_stereo::MapStats map_stats_;
  std::string sensor_model_;
  double max_range_sum_m_ = 0.0;
  uint64_t max_range_clouds_ = 0;
  hdr_stereo::ExposureLimits last_limits_;
  std::optional<sensor_msgs::CameraInfo> left_info_, right_info_;
  std::vector<Eigen::Vector3d> path_;
  uint64_t frames_matched_ = 0, probes_ = 0;
  double valid_fraction_sum_ = 0.0, processing_time_sum_s_ = 0.0;
  bool finished_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_run_monitor");
  // Outlives the monitor: when the last handle goes, roscpp shuts down and a
  // FATAL about a bad parameter would never be printed.
  ros::NodeHandle keep_alive;
  try {
    SimRunMonitor monitor;
    ros::spin();
  } catch (const std::exception& error) {
    ROS_FATAL("sim_run_monitor: %s", error.what());
    return 1;
  }
  return 0;
}
