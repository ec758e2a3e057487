#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <hdr_stereo/BoundingBoxQuery.h>
#include <hdr_stereo/MapperConfig.h>
#include <hdr_stereo/SaveMap.h>
#include <nav_msgs/OccupancyGrid.h>
#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
#include <octomap_msgs/GetOctomap.h>
#endif
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <boost/thread/recursive_mutex.hpp>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "hdr_stereo/common/drop_log.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "mapper_node_params.h"
#include "octomap_server_params.h"

namespace hdr_stereo_ros {

// mapper_node's ROS side: points2 through a tf2 MessageFilter into the world
// frame, each cloud integrated into the OccupancyMap; markers and centres at a
// fixed rate, MapStats per cloud, save_map and reset services. Subscriptions,
// tf and services run on the node's callback queue (ros::spin); each cloud with
// its pose then waits in a bounded queue for the integration thread, so a slow
// ray trace never blocks the subscriber: when ~integration_queue clouds wait,
// the oldest is dropped whole and counted (MapStats clouds_dropped). map_ is
// shared between the two threads under map_mutex_.
class Mapper {
 public:
  // Throws ParameterError (bad parameter) or MapFileError (map_file unreadable).
  Mapper(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~Mapper();

 private:
  void cloudReceived(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void cloudTransformable(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void cloudFailed(const sensor_msgs::PointCloud2ConstPtr& cloud,
                   tf2_ros::FilterFailureReason reason);
  void dropTimedOutClouds(const ros::WallTimerEvent& event);
  // reason: "tf" (no pose), "cloud" (unusable fields), "queue" (integration
  // behind); why: the details.
  void dropCloud(const sensor_msgs::PointCloud2& cloud, const std::string& reason,
                 const std::string& why);
  // Looks up the cloud's pose and queues it for the integration thread.
  void integrate(const sensor_msgs::PointCloud2ConstPtr& cloud);
  void integrationLoop();
  // Waits until the integration thread has integrated every queued cloud.
  void awaitIntegration();
  void publishStats(const std_msgs::Header& header);  // map_mutex_ held
  // Logs the sensor model and max range of the first cloud and of any cloud
  // whose model differs from the last one's.
  void reportSensorModel(const hdr_stereo::mapping::IntegrationResult& result);
  hdr_stereo::mapping::SensorModel last_model_reported_ = hdr_stereo::mapping::SensorModel::kDepth;
  bool model_reported_ = false;
  void publishMap(const ros::TimerEvent& event);  // publishMapUnguarded, allocation failures caught
  void publishMapUnguarded(const ros::TimerEvent& event);
  bool saveMap(hdr_stereo::SaveMap::Request& request, hdr_stereo::SaveMap::Response& response);
  bool reset(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  bool clearBox(hdr_stereo::BoundingBoxQuery::Request& request,
                hdr_stereo::BoundingBoxQuery::Response& response);
  void autosave(const ros::WallTimerEvent& event);
  void reconfigure(hdr_stereo::MapperConfig& config, std::uint32_t level);
#ifdef HDR_STEREO_HAVE_OCTOMAP_MSGS
  // octomap_server's octomap_binary / octomap_full (topics and services).
  bool octomapMsg(bool binary, octomap_msgs::Octomap& msg);  // map_mutex_ held
  ros::Publisher octomap_binary_pub_, octomap_full_pub_;
  ros::ServiceServer octomap_binary_srv_, octomap_full_srv_;
#endif
  // /diagnostics, once a second: clouds in (rate, tf timeouts, drops per
  // reason) and integration (rate, time per cloud, queue depth).
  void diagnoseInput(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseIntegration(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  MapperNodeParams params_;
  OctomapServerParams octomap_server_;
  std::mutex map_mutex_;  // map_ and the statistics published with it
  hdr_stereo::mapping::OccupancyMap map_;
  std::mutex drops_mutex_;  // clouds_dropped_ and drops_
  std::uint64_t clouds_dropped_ = 0;
  hdr_stereo::DropLog drops_{5.0};
  std::atomic<bool> map_changed_{true};

  // Clouds with their pose, waiting for the integration thread.
  struct Integration {
    sensor_msgs::PointCloud2ConstPtr cloud;
    Eigen::Isometry3d world_from_sensor;
  };
  std::mutex queue_mutex_;
  std::condition_variable queue_ready_;  // a cloud was queued (or stopping)
  std::condition_variable queue_idle_;   // a cloud was integrated
  std::deque<Integration> queue_;
  bool integrating_ = false;  // the thread holds a cloud taken from the queue
  bool stopping_ = false;
  std::thread integrator_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  ros::Subscriber cloud_sub_, cloud_in_sub_;  // points2, and octomap_server's cloud_in
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::PointCloud2>> tf_filter_;
  // Clouds inside the filter: when they arrived, and whether they timed out
  // (then the filter's later verdict on them is ignored).
  struct Pending {
    ros::WallTime arrival;
    bool timed_out = false;
  };
  std::map<const sensor_msgs::PointCloud2*, Pending> pending_;
  ros::WallTimer timeout_timer_;

  ros::Publisher markers_pub_;
  ros::Publisher centres_pub_;
  ros::Publisher free_markers_pub_;  // free_cells_vis_array
  ros::Publisher projected_pub_;     // projected_map (nav_msgs/OccupancyGrid)
  ros::Publisher stats_pub_;
  ros::ServiceServer save_srv_;
  ros::ServiceServer reset_srv_;
  ros::ServiceServer clear_bbx_srv_;
  ros::Timer publish_timer_;
  ros::WallTimer autosave_timer_;
  // The server's own lock, held when the node sets the server's values
  // (updateConfig), as dynamic_reconfigure asks; declared before the server,
  // so that it outlives it.
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<hdr_stereo::MapperConfig>> reconfigure_server_;

  // What the diagnostics report. Counters since start (reset does not clear
  // them: they describe the node, not the map); rates over the last report.
  struct Activity {
    std::uint64_t received = 0;     // clouds in
    std::uint64_t integrated = 0;   // clouds integrated
    std::uint64_t tf_timeouts = 0;  // clouds whose transform did not come within tf_timeout
    double last_integration_s = 0.0, total_integration_s = 0.0, max_integration_s = 0.0;
    std::size_t max_queue = 0;  // deepest integration queue seen
  };
  std::mutex activity_mutex_;
  Activity activity_;
  // At the previous report of each task: counts and wall time.
  struct Mark {
    ros::WallTime time;
    std::uint64_t count = 0;
    std::uint64_t drops = 0;
  };
  Mark input_mark_, integration_mark_;
  diagnostic_updater::Updater diagnostics_;
  ros::WallTimer diagnostics_timer_;
  hdr_stereo::MapperConfig last_good_config_;  // what a rejected reconfigure reverts to
};

}  // namespace hdr_stereo_ros
