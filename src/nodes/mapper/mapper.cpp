#include "mapper.h"

#include <tf2_eigen/tf2_eigen.h>
#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
#include <octomap_msgs/conversions.h>
#endif

#include <algorithm>
#include <stdexcept>

#include "hdr_stereo/common/save_directory.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/projected_map.h"
#include "hdr_stereo/ros/map_conversion.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace hdr_stereo_ros {

namespace {

const char* reasonText(tf2_ros::FilterFailureReason reason) {
  switch (reason) {
    case tf2_ros::filter_failure_reasons::OutTheBack:
      return "its stamp is older than the tf buffer";
    case tf2_ros::filter_failure_reasons::EmptyFrameID:
      return "its frame_id is empty";
    default:
      return "the queue of clouds waiting for tf overflowed";
  }
}

}  // namespace

Mapper::Mapper(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      params_(readMapperNodeParams(pnh)),
      octomap_server_(readOctomapServerParams(pnh)),
      map_(params_.occupancy, params_.integration),
      tf_listener_(tf_buffer_),
      diagnostics_(nh, pnh, pnh.getNamespace()) {
  // Statuses named by the private namespace, not the process: as a nodelet the
  // process is the manager, shared with the other nodelets.
  for (const auto& ignored : octomap_server_.ignored) ROS_WARN("mapper: %s", ignored.c_str());
  const bool latch = octomap_server_.latch;
  if (!params_.map_file.empty()) {
    map_.load(params_.map_file);
    const double resolution = map_.tree().getResolution();
    if (!(resolution >= kMinResolutionM && resolution <= kMaxResolutionM)) {
      throw hdr_stereo::mapping::MapFileError(
          "'" + params_.map_file + "' has a resolution of " + std::to_string(resolution) +
          " m, outside ~resolution's range [" + std::to_string(kMinResolutionM) + ", " +
          std::to_string(kMaxResolutionM) + "] m");
    }
    ROS_INFO("loaded map %s: %zu occupied voxels at %.3f m", params_.map_file.c_str(),
             static_cast<std::size_t>(map_.statistics().occupied_voxels),
             map_.tree().getResolution());
  }
  markers_pub_ =
      nh_.advertise<visualization_msgs::MarkerArray>("occupied_cells_vis_array", 1, latch);
  free_markers_pub_ =
      nh_.advertise<visualization_msgs::MarkerArray>("free_cells_vis_array", 1, latch);
  projected_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("projected_map", 1, latch);
#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
  octomap_binary_pub_ = nh_.advertise<octomap_msgs::Octomap>("octomap_binary", 1, latch);
  octomap_full_pub_ = nh_.advertise<octomap_msgs::Octomap>("octomap_full", 1, latch);
  const auto serve = [this](bool binary) {
    return [this, binary](octomap_msgs::GetOctomap::Request&,
                          octomap_msgs::GetOctomap::Response& response) {
      awaitIntegration();
      std::lock_guard<std::mutex> lock(map_mutex_);
      return octomapMsg(binary, response.map);
    };
  };
  octomap_binary_srv_ =
      nh_.advertiseService<octomap_msgs::GetOctomap::Request, octomap_msgs::GetOctomap::Response>(
          "octomap_binary", serve(true));
  octomap_full_srv_ =
      nh_.advertiseService<octomap_msgs::GetOctomap::Request, octomap_msgs::GetOctomap::Response>(
          "octomap_full", serve(false));
#endif
  centres_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("octomap_point_cloud_centers", 1, latch);
  stats_pub_ = nh_.advertise<hdr_stereo::MapStats>("map_stats", 10);
  save_srv_ = nh_.advertiseService("save_map", &Mapper::saveMap, this);
  reset_srv_ = nh_.advertiseService("reset", &Mapper::reset, this);
  clear_bbx_srv_ = nh_.advertiseService("clear_bbx", &Mapper::clearBox, this);

  tf_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>>(
      tf_buffer_, params_.world_frame, static_cast<std::uint32_t>(params_.queue_size), nh_);
  tf_filter_->registerCallback(&Mapper::cloudTransformable, this);
  tf_filter_->registerFailureCallback(
      [this](const sensor_msgs::PointCloud2ConstPtr& cloud, tf2_ros::FilterFailureReason reason) {
        cloudFailed(cloud, reason);
      });
  cloud_sub_ = nh_.subscribe("points2", static_cast<std::uint32_t>(params_.queue_size),
                             &Mapper::cloudReceived, this);
  // octomap_server's input name as well (a launch file remapping cloud_in
  // works unchanged); once only when both name the same topic.
  if (nh_.resolveName("cloud_in") != nh_.resolveName("points2")) {
    cloud_in_sub_ = nh_.subscribe("cloud_in", static_cast<std::uint32_t>(params_.queue_size),
                                  &Mapper::cloudReceived, this);
  }
  const double check_period = std::max(0.01, std::min(0.1, params_.tf_timeout_s / 4));
  timeout_timer_ =
      nh_.createWallTimer(ros::WallDuration(check_period), &Mapper::dropTimedOutClouds, this);

  publish_timer_ =
      nh_.createTimer(ros::Duration(1.0 / params_.publish_rate_hz), &Mapper::publishMap, this);
  if (params_.autosave_period_s > 0.0) {
    autosave_timer_ =
        nh_.createWallTimer(ros::WallDuration(params_.autosave_period_s), &Mapper::autosave, this);
  }
  // The server starts from the (validated) parameter server values.
  last_good_config_ = hdr_stereo::MapperConfig::__getDefault__();
  last_good_config_.min_range = params_.integration.min_range;
  last_good_config_.max_range = params_.integration.max_range;
  last_good_config_.clear_beyond_max_range = params_.integration.clear_beyond_max_range;
  last_good_config_.hit_threshold = params_.integration.hit_threshold;
  last_good_config_.publish_rate = params_.publish_rate_hz;
  reconfigure_server_ = std::make_unique<dynamic_reconfigure::Server<hdr_stereo::MapperConfig>>(
      reconfigure_mutex_, pnh_);
  // The server read ~max_range etc. itself: give it the values in force (an
  // octomap_server alias such as sensor_model/max_range included), or its
  // first callback would set the defaults back.
  {
    std::lock_guard<boost::recursive_mutex> lock(reconfigure_mutex_);
    reconfigure_server_->updateConfig(last_good_config_);
  }
  reconfigure_server_->setCallback([this](hdr_stereo::MapperConfig& config, std::uint32_t level) {
    reconfigure(config, level);
  });
  diagnostics_.setHardwareID("none");
  input_mark_.time = integration_mark_.time = ros::WallTime::now();
  diagnostics_.add("clouds in", this, &Mapper::diagnoseInput);
  diagnostics_.add("integration", this, &Mapper::diagnoseIntegration);
  diagnostics_timer_ = nh_.createWallTimer(
      ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
  integrator_ = std::thread([this] { integrationLoop(); });
}

Mapper::~Mapper() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stopping_ = true;
  }
  queue_ready_.notify_all();
  queue_idle_.notify_all();
  integrator_.join();
}

void Mapper::cloudReceived(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  {
    std::lock_guard<std::mutex> lock(activity_mutex_);
    ++activity_.received;
  }
  pending_[cloud.get()] = Pending{ros::WallTime::now(), false};
  tf_filter_->add(cloud);  // may call cloudTransformable or cloudFailed right away
}

void Mapper::cloudTransformable(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  const auto it = pending_.find(cloud.get());
  const bool timed_out = it != pending_.end() && it->second.timed_out;
  if (it != pending_.end()) pending_.erase(it);
  if (!timed_out) integrate(cloud);
}

void Mapper::cloudFailed(const sensor_msgs::PointCloud2ConstPtr& cloud,
                         tf2_ros::FilterFailureReason reason) {
  const auto it = pending_.find(cloud.get());
  const bool timed_out = it != pending_.end() && it->second.timed_out;
  if (it != pending_.end()) pending_.erase(it);
  if (!timed_out) dropCloud(*cloud, "tf", reasonText(reason));
}

void Mapper::dropTimedOutClouds(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  for (auto& [cloud, pending] : pending_) {
    if (!pending.timed_out && (now - pending.arrival).toSec() > params_.tf_timeout_s) {
      pending.timed_out = true;
      {
        std::lock_guard<std::mutex> lock(activity_mutex_);
        ++activity_.tf_timeouts;
      }
      dropCloud(*cloud, "tf",
                "no transform within tf_timeout = " + std::to_string(params_.tf_timeout_s) + " s");
    }
  }
}

void Mapper::dropCloud(const sensor_msgs::PointCloud2& cloud, const std::string& reason,
                       const std::string& why) {
  // Called from the subscriber's thread and the integration thread.
  std::lock_guard<std::mutex> lock(drops_mutex_);
  ++clouds_dropped_;
  // One throttle per reason: a bad cloud is not hidden behind missing tf.
  if (!drops_.count(reason, ros::WallTime::now().toSec())) return;
  ROS_WARN("dropping cloud in frame '%s' at %.3f (to '%s'): %s [%llu dropped for %s, %llu in all]",
           cloud.header.frame_id.c_str(), cloud.header.stamp.toSec(), params_.world_frame.c_str(),
           why.c_str(), static_cast<unsigned long long>(drops_.count(reason)), reason.c_str(),
           static_cast<unsigned long long>(clouds_dropped_));
}

void Mapper::integrate(const sensor_msgs::PointCloud2ConstPtr& cloud) {
  Integration job{cloud, Eigen::Isometry3d::Identity()};
  try {
    job.world_from_sensor = tf2::transformToEigen(tf_buffer_.lookupTransform(
        params_.world_frame, cloud->header.frame_id, cloud->header.stamp));
  } catch (const tf2::TransformException& error) {
    dropCloud(*cloud, "tf", error.what());
    return;
  }
  sensor_msgs::PointCloud2ConstPtr dropped;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (static_cast<int>(queue_.size()) >= params_.integration_queue) {
      dropped = queue_.front().cloud;  // the oldest: the map gets the newest view
      queue_.pop_front();
    }
    queue_.push_back(std::move(job));
    std::lock_guard<std::mutex> activity_lock(activity_mutex_);
    activity_.max_queue = std::max(activity_.max_queue, queue_.size());
  }
  queue_ready_.notify_one();
  if (dropped) {
    dropCloud(*dropped, "queue",
              "integration is behind: ~integration_queue = " +
                  std::to_string(params_.integration_queue) + " clouds waiting");
  }
}

void Mapper::integrationLoop() {
  for (;;) {
    Integration job;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_ready_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      integrating_ = true;
    }
    const sensor_msgs::PointCloud2& cloud = *job.cloud;
    try {
      // An organised stereo cloud is mostly NaN (no disparity): drop those
      // before the transform rather than after (the integrator would).
      // The points' depth uncertainty (stereo_node's fields) goes along.
      auto sensor_points = fromPointCloud2(cloud);
      auto uncertainty = uncertaintyFromPointCloud2(cloud);
      const bool has_uncertainty = uncertainty.size() == sensor_points.size();
      std::size_t kept = 0;
      for (std::size_t i = 0; i < sensor_points.size(); ++i) {
        if (!sensor_points[i].allFinite()) continue;
        sensor_points[kept] = sensor_points[i];
        if (has_uncertainty) uncertainty[kept] = uncertainty[i];
        ++kept;
      }
      sensor_points.resize(kept);
      uncertainty.resize(has_uncertainty ? kept : 0);
      auto points = hdr_stereo::mapping::transformCloud(sensor_points, job.world_from_sensor);
      // octomap_server's pointcloud_min/max_*: the points outside the box go,
      // with their uncertainty.
      const auto& box = octomap_server_.pointcloud_box;
      if (box.bounded()) {
        std::size_t inside = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
          if (!box.contains(points[i])) continue;
          points[inside] = points[i];
          if (has_uncertainty) uncertainty[inside] = uncertainty[i];
          ++inside;
        }
        points.resize(inside);
        if (has_uncertainty) uncertainty.resize(inside);
      }
      std::lock_guard<std::mutex> lock(map_mutex_);
      const auto start = ros::WallTime::now();
      const auto result = map_.integrate(points, job.world_from_sensor.translation().cast<float>(),
                                         has_uncertainty ? &uncertainty : nullptr);
      const double seconds = (ros::WallTime::now() - start).toSec();
      reportSensorModel(result);
      {
        std::lock_guard<std::mutex> activity_lock(activity_mutex_);
        ++activity_.integrated;
        activity_.last_integration_s = seconds;
        activity_.total_integration_s += seconds;
        activity_.max_integration_s = std::max(activity_.max_integration_s, seconds);
      }
      map_changed_ = true;
      std_msgs::Header header = cloud.header;
      header.frame_id = params_.world_frame;
      publishStats(header);
    } catch (const std::invalid_argument& error) {  // bad fields or origin outside the map
      dropCloud(cloud, "cloud", error.what());
    } catch (const std::bad_alloc&) {
      dropCloud(cloud, "memory", "out of memory while integrating it");
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex_);
      integrating_ = false;
    }
    queue_idle_.notify_all();
  }
}

void Mapper::awaitIntegration() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  queue_idle_.wait(lock, [this] { return stopping_ || (queue_.empty() && !integrating_); });
}

void Mapper::reportSensorModel(const hdr_stereo::mapping::IntegrationResult& result) {
  if (model_reported_ && result.sensor_model == last_model_reported_) return;
  model_reported_ = true;
  last_model_reported_ = result.sensor_model;
  if (result.sensor_model == hdr_stereo::mapping::SensorModel::kDepth) {
    ROS_INFO(
        "mapper: depth sensor model: points are hits out to %.2f m, where their range "
        "sigma (the rig's f, B and the frame's measured disparity noise) reaches half a "
        "voxel (map_stats max_range_m follows it cloud by cloud)",
        result.max_range_m);
  } else {
    ROS_INFO("mapper: constant sensor model (%s) out to %.2f m",
             map_.integrationParams().sensor_model == hdr_stereo::mapping::SensorModel::kDepth
                 ? "the cloud has no range_sigma/footprint fields"
                 : "~sensor_model constant",
             result.max_range_m);
  }
}

void Mapper::publishStats(const std_msgs::Header& header) {
  hdr_stereo::MapStats stats = toMapStats(map_.statistics(), header);
  std::lock_guard<std::mutex> lock(drops_mutex_);
  stats.clouds_dropped = clouds_dropped_;
  for (const auto& [reason, count] : drops_.counts()) {
    stats.drop_reasons.push_back(reason);
    stats.drop_counts.push_back(count);
  }
  stats_pub_.publish(stats);
}

void Mapper::publishMap(const ros::TimerEvent& event) {
  if (!map_changed_.exchange(false)) return;
  // Everything published is derived from the map, which a loaded file may
  // make huge: a failed allocation skips this publication, not the node.
  try {
    publishMapUnguarded(event);
  } catch (const std::bad_alloc&) {
    ROS_ERROR_THROTTLE(60.0, "publishing the map: out of memory; skipped (the map is kept)");
  }
}

void Mapper::publishMapUnguarded(const ros::TimerEvent&) {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lock(map_mutex_);
  // As octomap_server: latched topics at every change, the others only when
  // someone listens (~latch false).
  const auto wanted = [](const ros::Publisher& pub) {
    return pub.isLatched() || pub.getNumSubscribers() > 0;
  };
  if (wanted(markers_pub_)) {
    markers_pub_.publish(toOccupiedCellsMarkers(map_.tree(), params_.world_frame, now));
  }
  if (wanted(centres_pub_)) {
    centres_pub_.publish(toOccupiedCentres(map_.tree(), params_.world_frame, now));
  }
  // As octomap_server: free cells only with ~publish_free_space (an empty array otherwise).
  if (wanted(free_markers_pub_)) {
    free_markers_pub_.publish(params_.publish_free_space
                                  ? toFreeCellsMarkers(map_.tree(), params_.world_frame, now)
                                  : visualization_msgs::MarkerArray());
  }
  if (wanted(projected_pub_)) {
    try {
      projected_pub_.publish(
          toOccupancyGrid(hdr_stereo::mapping::projectMap(map_.tree(), params_.occupancy_min_z,
                                                          params_.occupancy_max_z),
                          params_.world_frame, now));
    } catch (const hdr_stereo::mapping::ProjectedMapTooLarge& error) {
      ROS_ERROR_THROTTLE(60.0, "projected_map not published: %s", error.what());
    }
  }
#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
  // Latched, as octomap_server with latch: a late subscriber gets the last map.
  for (const bool binary : {true, false}) {
    octomap_msgs::Octomap msg;
    if (octomapMsg(binary, msg)) (binary ? octomap_binary_pub_ : octomap_full_pub_).publish(msg);
  }
#endif
}

bool Mapper::saveMap(hdr_stereo::SaveMap::Request& request,
                     hdr_stereo::SaveMap::Response& response) {
  // Any client of the ROS graph may call this: the path must be absolute
  // (relative to the mapper's working directory the file would land where the
  // caller does not look) and resolve into ~save_directory, links included.
  std::string file;
  try {
    file =
        hdr_stereo::resolveSavePath(request.path, params_.real_save_directory, "~save_directory");
  } catch (const hdr_stereo::SavePathError& error) {
    response.success = false;
    response.message = error.what();
    ROS_ERROR("save_map: %s", response.message.c_str());
    return true;
  }
  awaitIntegration();  // the map holds every cloud received before the call
  std::lock_guard<std::mutex> lock(map_mutex_);
  try {
    map_.save(file);
    response.success = true;
    response.message = "wrote " + std::to_string(map_.statistics().occupied_voxels) +
                       " occupied voxels to " + request.path;
    ROS_INFO("%s", response.message.c_str());
  } catch (const hdr_stereo::mapping::MapFileError& error) {
    response.success = false;
    response.message = error.what();
    ROS_ERROR("save_map: %s", error.what());
  } catch (const std::bad_alloc&) {
    response.success = false;
    response.message = "cannot save to '" + request.path + "': out of memory serializing the map";
    ROS_ERROR("save_map: %s", response.message.c_str());
  }
  return true;
}

void Mapper::autosave(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(map_mutex_);
  try {
    // Resolved again each time: a link put at the path since the start counts.
    const std::string file = hdr_stereo::resolveSavePath(
        params_.autosave_path, params_.real_save_directory, "~save_directory");
    map_.save(file);  // atomic: a crash now leaves the previous autosave whole
    ROS_DEBUG("autosaved the map to %s", params_.autosave_path.c_str());
  } catch (const hdr_stereo::mapping::MapFileError& error) {
    ROS_ERROR_THROTTLE(60.0, "autosave failed: %s", error.what());
  } catch (const hdr_stereo::SavePathError& error) {
    ROS_ERROR_THROTTLE(60.0, "autosave failed: %s", error.what());
  } catch (const std::bad_alloc&) {
    ROS_ERROR_THROTTLE(60.0, "autosave failed: out of memory serializing the map");
  }
}

bool Mapper::reset(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queue_.clear();  // clouds from before the reset
  }
  awaitIntegration();  // nor the one being integrated
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    map_.reset();
    std::lock_guard<std::mutex> drops_lock(drops_mutex_);
    clouds_dropped_ = 0;
    drops_.reset();
  }
  map_changed_ = true;
  publishMap(ros::TimerEvent());
  std_msgs::Header header;
  header.stamp = ros::Time::now();
  header.frame_id = params_.world_frame;
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    publishStats(header);
  }
  ROS_INFO("map reset");
  return true;
}

bool Mapper::clearBox(hdr_stereo::BoundingBoxQuery::Request& request,
                      hdr_stereo::BoundingBoxQuery::Response&) {
  awaitIntegration();  // the clouds received before the call are in the map first
  std::size_t leaves = 0;
  {
    std::lock_guard<std::mutex> lock(map_mutex_);
    leaves = map_.clearBox(Eigen::Vector3d(request.min.x, request.min.y, request.min.z),
                           Eigen::Vector3d(request.max.x, request.max.y, request.max.z));
  }
  ROS_INFO("clear_bbx: %zu leaves in (%.2f, %.2f, %.2f) .. (%.2f, %.2f, %.2f) set free", leaves,
           request.min.x, request.min.y, request.min.z, request.max.x, request.max.y,
           request.max.z);
  map_changed_ = true;
  publishMap(ros::TimerEvent());
  return true;
}

void Mapper::reconfigure(hdr_stereo::MapperConfig& config, std::uint32_t) {
  // NaN passes dynamic_reconfigure's clamp: revert the whole request.
  const std::string range_error = configRangeError(config);
  if (!range_error.empty()) {
    ROS_ERROR("reconfigure rejected: %s; keeping the previous settings", range_error.c_str());
    config = last_good_config_;
    return;
  }
  std::lock_guard<std::mutex> lock(map_mutex_);
  hdr_stereo::mapping::IntegrationParams integration = map_.integrationParams();
  integration.min_range = config.min_range;
  integration.max_range = config.max_range;
  integration.clear_beyond_max_range = config.clear_beyond_max_range;
  integration.hit_threshold = config.hit_threshold;
  const std::string error = integration.validate();
  if (!error.empty()) {
    ROS_ERROR("reconfigure rejected: %s; keeping the previous settings", error.c_str());
    const auto& kept = map_.integrationParams();
    config.min_range = kept.min_range;
    config.max_range = kept.max_range;
    config.clear_beyond_max_range = kept.clear_beyond_max_range;
    config.hit_threshold = kept.hit_threshold;
  } else {
    map_.setIntegrationParams(integration);
  }
  if (config.publish_rate != params_.publish_rate_hz) {
    params_.publish_rate_hz = config.publish_rate;
    publish_timer_.setPeriod(ros::Duration(1.0 / config.publish_rate));
  }
  last_good_config_ = config;
}

#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
bool Mapper::octomapMsg(bool binary, octomap_msgs::Octomap& msg) {
  msg.header.frame_id = params_.world_frame;
  msg.header.stamp = ros::Time::now();
  // binaryMapToMsg serialises with writeBinaryConst: the live log-odds stay.
  const bool ok = binary ? octomap_msgs::binaryMapToMsg(map_.tree(), msg)
                         : octomap_msgs::fullMapToMsg(map_.tree(), msg);
  if (!ok)
    ROS_ERROR_THROTTLE(5.0, "could not serialise the map for octomap_%s",
                       binary ? "binary" : "full");
  return ok;
}
#endif

void Mapper::diagnoseInput(diagnostic_updater::DiagnosticStatusWrapper& status) {
  Activity activity;
  {
    std::lock_guard<std::mutex> lock(activity_mutex_);
    activity = activity_;
  }
  std::map<std::string, std::uint64_t> drops;
  std::uint64_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(drops_mutex_);
    drops = drops_.counts();
    dropped = drops_.total();
  }
  const ros::WallTime now = ros::WallTime::now();
  const double period = std::max(1e-3, (now - input_mark_.time).toSec());
  const std::uint64_t new_drops = dropped - std::min(dropped, input_mark_.drops);
  if (new_drops > 0) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "%llu clouds dropped since the last report",
                    static_cast<unsigned long long>(new_drops));
  } else if (activity.received == input_mark_.count) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "no cloud since the last report");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "clouds coming in");
  }
  status.add("input rate [Hz]",
             static_cast<double>(activity.received - input_mark_.count) / period);
  status.add("clouds received", activity.received);
  status.add("tf timeouts", activity.tf_timeouts);
  status.add("clouds dropped", dropped);
  // Every reason mapper_node drops for, 0 when none yet, so the keys are stable.
  for (const char* reason : {"tf", "cloud", "queue", "memory"}) {
    const auto it = drops.find(reason);
    status.add(std::string("dropped: ") + reason, it == drops.end() ? 0 : it->second);
  }
  status.add("tf timeout [s]", params_.tf_timeout_s);
  input_mark_ = Mark{now, activity.received, dropped};
}

void Mapper::diagnoseIntegration(diagnostic_updater::DiagnosticStatusWrapper& status) {
  Activity activity;
  {
    std::lock_guard<std::mutex> lock(activity_mutex_);
    activity = activity_;
  }
  std::size_t depth = 0;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    depth = queue_.size();
  }
  const ros::WallTime now = ros::WallTime::now();
  const double period = std::max(1e-3, (now - integration_mark_.time).toSec());
  if (static_cast<int>(depth) >= params_.integration_queue) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "integration queue full: integration is behind the clouds");
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "keeping up");
  }
  status.add("integration rate [Hz]",
             static_cast<double>(activity.integrated - integration_mark_.count) / period);
  status.add("clouds integrated", activity.integrated);
  status.add("integration time, last [ms]", 1e3 * activity.last_integration_s);
  status.add("integration time, mean [ms]",
             activity.integrated ? 1e3 * activity.total_integration_s / activity.integrated : 0.0);
  status.add("integration time, max [ms]", 1e3 * activity.max_integration_s);
  status.add("queue depth", depth);
  status.add("queue depth, max", activity.max_queue);
  status.add("queue capacity", params_.integration_queue);
  integration_mark_ = Mark{now, activity.integrated, 0};
}

}  // namespace hdr_stereo_ros
