#pragma once

// camera_node's driver (as camera1394's driver1394): the grab loop, the
// publishers, parameters, dynamic_reconfigure and diagnostics. The exposure
// decisions are the core's ExposureScheduler; this class only moves frames,
// commands and N between it, the camera backend and ROS.
//
// Time: frames carry the backend's stamp (wall clock on hardware, scene time on
// the simulator). On the simulator with ~publish_clock the node drives /clock
// with scene time, paced at ~rate_factor x real time, and (~wait_for_probe_stats)
// waits for the N of each probe sample before rendering on, so the limits do
// not depend on how fast the machine runs the stereo node.

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <dynamic_reconfigure/server.h>
#include <hdr_stereo/CameraConfig.h>
#include <hdr_stereo/DisparityStats.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "backend.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "rig_tf.h"
#include "stereo_camera_info.h"

namespace hdr_stereo_ros {

class CameraDriver {
 public:
  // Makes the dc1394 backend from the private parameters (tests: on a fake bus).
  using Dc1394BackendMaker = std::function<Backend(const ros::NodeHandle& pnh)>;

  // Throws hdr_stereo_ros::ParameterError on a bad parameter.
  CameraDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
               Dc1394BackendMaker make_dc1394 = nullptr);

  // Grabs and publishes until shutdown or stop(), serving the callbacks of
  // nh's queue in between (the global queue, or a nodelet's own).
  void spin();
  // Makes spin() return after the current frame (any thread; nodelet unload).
  void stop() { stop_ = true; }

 private:
  void step();
  bool running() const { return !stop_ && ros::ok(); }
  void spinCallbacks();
  // Camera faults (any backend): a run of failed grabs, frames after it,
  // gaps in the frame numbers, a frame not at the exposure commanded.
  void onGrabFailed();
  // A response delay the backend measured replaces the configured or assumed one.
  void adoptMeasuredDelay();
  bool responseDelayKnown() const;
  void onGrabbed(const hdr_stereo::camera::StereoFrame& frame);
  void checkExposureTaken(const hdr_stereo::camera::StereoFrame& frame,
                          hdr_stereo::exposure::FramePlan* plan);
  void publishFrame(const hdr_stereo::camera::StereoFrame& frame,
                    const hdr_stereo::exposure::FramePlan& plan, const ros::Time& stamp);
  void publishProbeResult(const ros::Time& stamp);
  void awaitProbeStats(double stamp_s);
  void awaitStereoNode();
  void pace(double stamp_s);
  void refreshExposureSpace();
  void applyMode();

  ros::Time rosStamp(double stamp_s);
  double sceneStamp(const ros::Time& stamp) const;

  void onDisparityStats(const hdr_stereo::DisparityStats::ConstPtr& stats);
  void onReconfigure(hdr_stereo::CameraConfig& config, uint32_t level);
  void diagnoseCamera(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseExposure(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::atomic<bool> stop_{false};
  std::string backend_name_;
  Backend backend_;
  std::unique_ptr<hdr_stereo::exposure::ExposureSpace> space_;
  std::unique_ptr<hdr_stereo::exposure::ExposureScheduler> scheduler_;
  std::unique_ptr<StereoCameraInfo> camera_info_;

  // Parameters.
  std::string frame_id_;
  bool publish_rect_ = false;
  bool publish_clock_ = false;
  double rate_factor_ = 1.0;
  bool wait_for_probe_stats_ = true;
  double stats_wait_timeout_s_ = 5.0;
  double wait_for_stereo_s_ = 0.0;
  double clock_start_s_ = 0.0;

  image_transport::ImageTransport image_transport_;
  image_transport::Publisher left_raw_pub_, right_raw_pub_, left_rect_pub_, right_rect_pub_;
  ros::Publisher left_info_pub_, right_info_pub_, exposure_info_pub_, exposure_limits_pub_;
  ros::Publisher clock_pub_;
  ros::Subscriber stats_sub_;
  std::unique_ptr<RigTf> rig_tf_;  // with ~publish_tf
  std::unique_ptr<dynamic_reconfigure::Server<hdr_stereo::CameraConfig>> reconfigure_;
  hdr_stereo::CameraConfig last_good_config_;  // what a rejected reconfigure reverts to
  diagnostic_updater::Updater diagnostics_;
  double expected_rate_hz_ = 25.0;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> frame_rate_;

  // Time.
  std::optional<double> stamp_offset_s_;  // ROS time - frame stamp
  std::optional<double> pace_scene_s_;    // pacing reference: scene stamp ...
  ros::WallTime pace_wall_;               // ... at this wall time

  // State for diagnostics.
  bool camera_auto_ = false;
  // The response delay the scheduler labels frames with, and where it comes
  // from (ExposureInfo DELAY_KNOWN, DELAY_ASSUMED or DELAY_MEASURED).
  double response_delay_s_ = 0.2;
  uint8_t response_delay_source_ = 0;
  std::string last_error_;
  uint64_t frames_ = 0;
  uint64_t grab_failures_ = 0;
  uint64_t probes_updated_ = 0;
  uint64_t probes_kept_ = 0;
  uint64_t probes_full_range_ = 0;
  uint64_t stats_waits_timed_out_ = 0;
  bool stats_silent_ = false;  // a probe wait timed out, no disparity_stats since
  std::string last_probe_status_;
  // Camera faults, for diagnostics.
  bool outage_ = false;  // grabs failing since outage_start_
  ros::WallTime outage_start_;
  uint64_t outage_failures_ = 0;
  bool was_reopening_ = false;  // the recovery had closed the camera at the last failure
  uint64_t outages_ = 0;
  std::optional<uint64_t> last_sequence_;
  uint64_t frames_missing_ = 0;
  uint64_t frames_missing_reported_ = 0;  // at the last diagnostics report
  uint64_t not_taken_reported_ = 0;
  uint64_t frames_not_at_command_ = 0;
};

}  // namespace hdr_stereo_ros
