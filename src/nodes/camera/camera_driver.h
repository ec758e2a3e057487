#pragma once

// camera_node's driver (as camera1394's driver1394): the grab loop, the
// publishers, parameters and dynamic_reconfigure. The exposure decisions are
// the core's ExposureScheduler; this class only moves frames, commands and N
// between it, the camera backend and ROS. Time (stamps, the simulator's clock
// and pacing) is SimClock's; faults and statuses are CameraDiagnostics'.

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
#include "camera_diagnostics.h"
#include "hdr_stereo/camera/feature_delay_line.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/exposure_transition.h"
#include "rig_tf.h"
#include "sim_clock.h"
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
  // A grab failed: counted, and on the simulator /clock goes on.
  void onGrabFailed(const std::string& error);
  // A response delay the backend measured replaces the configured or assumed one.
  void adoptMeasuredDelay();
  bool responseDelayKnown() const;
  // The frame's label corrected by what its eyes were exposed at
  // (exposure_transition.h).
  hdr_stereo::exposure::FrameExposure checkExposureTaken(
      const hdr_stereo::camera::StereoFrame& frame, hdr_stereo::exposure::FramePlan* plan);
  void publishFrame(const hdr_stereo::camera::StereoFrame& frame,
                    const hdr_stereo::exposure::FramePlan& plan,
                    const hdr_stereo::exposure::FrameExposure& shown, const ros::Time& stamp);
  void publishProbeResult(const ros::Time& stamp);
  // The scheduler's command (if any) to the camera, through delay_line_ on dc1394.
  void commandExposure(const std::optional<double>& setting);
  // The stereo node's topics are connected (images, infos, disparity_stats).
  bool stereoNodeConnected() const;
  void refreshExposureSpace();
  void applyMode();

  void onDisparityStats(const hdr_stereo::DisparityStats::ConstPtr& stats);
  void onReconfigure(hdr_stereo::CameraConfig& config, uint32_t level);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::atomic<bool> stop_{false};
  std::string backend_name_;
  Backend backend_;
  std::unique_ptr<hdr_stereo::exposure::ExposureSpace> space_;
  std::unique_ptr<hdr_stereo::exposure::ExposureScheduler> scheduler_;
  // Eyes apart by their levels where the backend does not report an eye's exposure.
  hdr_stereo::exposure::EyeLevelCheck levels_;
  hdr_stereo::camera::FeatureDelayLine delay_line_;  // dc1394: shutter and gain delays apart
  std::unique_ptr<StereoCameraInfo> camera_info_;

  // Parameters.
  std::string frame_id_;
  bool publish_rect_ = false;
  std::unique_ptr<SimClock> clock_;

  image_transport::ImageTransport image_transport_;
  image_transport::Publisher left_raw_pub_, right_raw_pub_, left_rect_pub_, right_rect_pub_;
  ros::Publisher left_info_pub_, right_info_pub_, exposure_info_pub_, exposure_limits_pub_;
  ros::Subscriber stats_sub_;
  std::unique_ptr<RigTf> rig_tf_;  // with ~publish_tf
  std::unique_ptr<dynamic_reconfigure::Server<hdr_stereo::CameraConfig>> reconfigure_;
  hdr_stereo::CameraConfig last_good_config_;  // what a rejected reconfigure reverts to
  std::unique_ptr<CameraDiagnostics> diagnostics_;

  bool camera_auto_ = false;
  // The response delay the scheduler labels frames with, and where it comes
  // from (ExposureInfo DELAY_KNOWN, DELAY_ASSUMED or DELAY_MEASURED).
  double response_delay_s_ = 0.2;
  uint8_t response_delay_source_ = 0;
};

}  // namespace hdr_stereo_ros
