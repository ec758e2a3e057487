#include "camera_driver.h"

#include <cv_bridge/cv_bridge.h>
#include <ros/callback_queue.h>
#include <rosgraph_msgs/Clock.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

#include "exposure_messages.h"
#include "hdr_stereo/ros/exposure_feedback.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {
namespace {

using hdr_stereo::CameraConfig;
using hdr_stereo::exposure::ExposureMode;

// The start values of cfg/Camera.cfg's parameters, each checked against the
// range declared there (the one place the ranges live).
CameraConfig startConfig(const ros::NodeHandle& pnh) {
  using hdr_stereo_ros::boundedParam;
  const CameraConfig d = CameraConfig::__getDefault__();
  const CameraConfig lo = CameraConfig::__getMin__();
  const CameraConfig hi = CameraConfig::__getMax__();
  CameraConfig c = d;
  c.mode = hdr_stereo_ros::choiceParam(pnh, "mode", d.mode, {"bracket", "auto", "fixed", "sweep"});
  c.pattern = hdr_stereo_ros::choiceParam(pnh, "pattern", d.pattern, {"ramp", "sawtooth", "sine"});
  c.limits = hdr_stereo_ros::choiceParam(pnh, "limits", d.limits, {"paper", "adaptive", "full"});
  c.reprobe_drop =
      boundedParam(pnh, "reprobe_drop", d.reprobe_drop, lo.reprobe_drop, hi.reprobe_drop);
  c.n_exposures = boundedParam(pnh, "n_exposures", d.n_exposures, lo.n_exposures, hi.n_exposures);
  c.probe_period =
      boundedParam(pnh, "probe_period", d.probe_period, lo.probe_period, hi.probe_period, "s");
  c.probe_settings =
      boundedParam(pnh, "probe_settings", d.probe_settings, lo.probe_settings, hi.probe_settings);
  c.settle_time =
      boundedParam(pnh, "settle_time", d.settle_time, lo.settle_time, hi.settle_time, "s");
  c.threshold_fraction = boundedParam(pnh, "threshold_fraction", d.threshold_fraction,
                                      lo.threshold_fraction, hi.threshold_fraction);
  c.min_valid_count = boundedParam(pnh, "min_valid_count", d.min_valid_count, lo.min_valid_count,
                                   hi.min_valid_count, "pixels");
  c.sample_timeout = boundedParam(pnh, "sample_timeout", d.sample_timeout, lo.sample_timeout,
                                  hi.sample_timeout, "s");
  c.fixed_setting =
      boundedParam(pnh, "fixed_setting", d.fixed_setting, lo.fixed_setting, hi.fixed_setting);
  c.sweep_settings =
      boundedParam(pnh, "sweep_settings", d.sweep_settings, lo.sweep_settings, hi.sweep_settings);
  c.auto_target = boundedParam(pnh, "auto_target", d.auto_target, lo.auto_target, hi.auto_target);
  return c;
}

// What is wrong with a reconfigure request, "" if nothing: a number outside
// its cfg range (NaN passes dynamic_reconfigure's clamp), a mode or pattern
// that is not one of the cfg's choices (the string edit_method is not enforced).
std::string reconfigureError(const CameraConfig& c) {
  if (!hdr_stereo::exposure::parseExposureMode(c.mode)) {
    return "mode '" + c.mode + "' is not one of: bracket auto fixed sweep";
  }
  if (!hdr_stereo::exposure::parseCyclePattern(c.pattern)) {
    return "pattern '" + c.pattern + "' is not one of: ramp sawtooth sine";
  }
  return hdr_stereo_ros::configRangeError(c);
}

hdr_stereo::exposure::SchedulerConfig schedulerConfig(const CameraConfig& c,
                                                      double response_delay_s,
                                                      bool response_delay_known) {
  hdr_stereo::exposure::SchedulerConfig s;
  s.response_delay_s = response_delay_s;
  s.response_delay_known = response_delay_known;
  s.limits = hdr_stereo::exposure::parseLimitsMode(c.limits).value_or(
      hdr_stereo::exposure::LimitsMode::kPaper);
  s.reprobe_drop = c.reprobe_drop;
  s.mode = hdr_stereo::exposure::parseExposureMode(c.mode).value_or(ExposureMode::kBracket);
  s.pattern = hdr_stereo::exposure::parseCyclePattern(c.pattern).value_or(
      hdr_stereo::exposure::CyclePatternType::kRampUpDown);
  s.n_exposures = c.n_exposures;
  s.probe_period_s = c.probe_period;
  s.probe_settings = c.probe_settings;
  s.settle_time_s = c.settle_time;
  s.threshold_fraction = c.threshold_fraction;
  s.min_valid_count = static_cast<uint32_t>(c.min_valid_count);
  s.sample_timeout_s = c.sample_timeout;
  s.fixed_setting = c.fixed_setting;
  s.sweep_settings = c.sweep_settings;
  s.auto_target = c.auto_target;
  return s;
}

bool sameRange(const hdr_stereo::camera::ExposureRange& a,
               const hdr_stereo::camera::ExposureRange& b) {
  return a.shutter_min_s == b.shutter_min_s && a.shutter_max_s == b.shutter_max_s &&
         a.gain_min_db == b.gain_min_db && a.gain_max_db == b.gain_max_db &&
         a.shutter_raw_min == b.shutter_raw_min && a.shutter_raw_max == b.shutter_raw_max &&
         a.gain_raw_min == b.gain_raw_min && a.gain_raw_max == b.gain_raw_max;
}

// Exposure settings closer than this are the same (the simulator's are exact).
constexpr double kSameSetting = 1e-3;

sensor_msgs::ImagePtr toImage(const cv::Mat& image, const std_msgs::Header& header) {
  return cv_bridge::CvImage(header, "mono8", image).toImageMsg();
}

}  // namespace

CameraDriver::CameraDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                           Dc1394BackendMaker make_dc1394)
    : nh_(nh), pnh_(pnh), image_transport_(nh), diagnostics_(nh, pnh, pnh.getNamespace()) {
  // Statuses named by the private namespace, not the process: as a nodelet the
  // process is the manager, shared with the other nodelets.
  backend_name_ = hdr_stereo_ros::choiceParam(pnh_, "backend", "sim", {"sim", "dc1394"});
  const CameraConfig start = startConfig(pnh_);
  frame_id_ = hdr_stereo_ros::typedParam(pnh_, "frame_id", std::string("stereo_optical"));
  const bool simulated = backend_name_ == "sim";
  // image_raw only by default, as camera1394: image_rect is the rectifier's
  // (stereo_image_proc's, in the same namespace) to publish.
  publish_rect_ = hdr_stereo_ros::typedParam(pnh_, "publish_rect", false);
  // The mount on /tf_static; the simulator's pose as a robot's, world -> base_link.
  if (hdr_stereo_ros::typedParam(pnh_, "publish_tf", true)) {
    rig_tf_ = std::make_unique<RigTf>(pnh_, frame_id_, simulated);
  }
  publish_clock_ = hdr_stereo_ros::typedParam(pnh_, "publish_clock", false);
  rate_factor_ = hdr_stereo_ros::boundedParam(pnh_, "rate_factor", 1.0, 0.0, 1000.0,
                                              "x real time (0: as fast as possible)");
  wait_for_probe_stats_ = hdr_stereo_ros::typedParam(pnh_, "wait_for_probe_stats", true);
  stats_wait_timeout_s_ =
      hdr_stereo_ros::boundedParam(pnh_, "stats_wait_timeout", 5.0, 0.0, 600.0, "s wall time");
  wait_for_stereo_s_ = hdr_stereo_ros::boundedParam(pnh_, "wait_for_stereo", 0.0, 0.0, 600.0,
                                                    "s wall time (sim backend)");
  clock_start_s_ =
      hdr_stereo_ros::boundedParam(pnh_, "clock_start", 1.0, 0.0, 1e9, "s of ROS time");
  if (publish_clock_ && !simulated) {
    throw hdr_stereo_ros::ParameterError("parameter ~publish_clock needs ~backend sim");
  }

  backend_ = simulated     ? makeSimBackend(pnh_, rate_factor_)
             : make_dc1394 ? make_dc1394(pnh_)
                           : makeDc1394Backend(pnh_);
  // The simulator knows its delay; a real camera's is known when configured,
  // else assumed (adaptive probes then settle, as the paper's do) until the
  // backend has measured it (adoptMeasuredDelay).
  response_delay_s_ = backend_.response_delay_s;
  response_delay_source_ =
      simulated || pnh_.hasParam("shutter_delay_frames") || pnh_.hasParam("gain_delay_frames")
          ? hdr_stereo::ExposureInfo::DELAY_KNOWN
          : hdr_stereo::ExposureInfo::DELAY_ASSUMED;
  const auto model = backend_.camera->model();
  if (simulated) {
    camera_info_ = std::make_unique<StereoCameraInfo>(model, frame_id_);
  } else {
    std::string left_url, right_url;
    left_url = hdr_stereo_ros::typedParam(pnh_, "left_camera_info_url", std::string(""));
    right_url = hdr_stereo_ros::typedParam(pnh_, "right_camera_info_url", std::string(""));
    camera_info_ = std::make_unique<StereoCameraInfo>(nh_, model, frame_id_, left_url, right_url);
  }
  refreshExposureSpace();
  expected_rate_hz_ = 1.0 / backend_.camera->framePeriod();
  try {
    scheduler_ = std::make_unique<hdr_stereo::exposure::ExposureScheduler>(
        schedulerConfig(start, response_delay_s_, responseDelayKnown()),
        backend_.camera->framePeriod(), space_->spanDb());
  } catch (const std::invalid_argument& e) {
    throw hdr_stereo_ros::ParameterError(e.what());
  }

  left_raw_pub_ = image_transport_.advertise("left/image_raw", 5);
  right_raw_pub_ = image_transport_.advertise("right/image_raw", 5);
  if (publish_rect_) {
    left_rect_pub_ = image_transport_.advertise("left/image_rect", 5);
    right_rect_pub_ = image_transport_.advertise("right/image_rect", 5);
  }
  left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("left/camera_info", 5);
  right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("right/camera_info", 5);
  exposure_info_pub_ = nh_.advertise<hdr_stereo::ExposureInfo>("exposure_info", 5);
  exposure_limits_pub_ = nh_.advertise<hdr_stereo::ExposureLimits>("exposure_limits", 5, true);
  // Every tick matters to a sim-time node (timers, stamps): a deep queue, as
  // /clock messages are tiny, so a briefly stalled subscriber misses none.
  if (publish_clock_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 100);
  stats_sub_ = nh_.subscribe("disparity_stats", 50, &CameraDriver::onDisparityStats, this);

  // The server reads the (already checked) start values and calls back once.
  last_good_config_ = start;
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<CameraConfig>>(pnh_);
  reconfigure_->setCallback(
      [this](CameraConfig& config, uint32_t level) { onReconfigure(config, level); });

  diagnostics_.setHardwareID(backend_.hardware_id);
  frame_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&expected_rate_hz_, &expected_rate_hz_, 0.1, 10),
      "frame rate");
  diagnostics_.add(*frame_rate_);
  diagnostics_.add("camera", this, &CameraDriver::diagnoseCamera);
  diagnostics_.add("exposure", this, &CameraDriver::diagnoseExposure);
  ROS_INFO("camera_node: backend %s (%s), %dx%d at %.3g Hz, mode %s", backend_name_.c_str(),
           backend_.hardware_id.c_str(), model.width, model.height, expected_rate_hz_,
           start.mode.c_str());
}

void CameraDriver::refreshExposureSpace() {
  const auto range = backend_.camera->exposureRange();
  if (space_ && sameRange(range, space_->range())) return;
  try {
    space_ = std::make_unique<hdr_stereo::exposure::ExposureSpace>(range,
                                                                   backend_.camera->framePeriod());
  } catch (const std::invalid_argument& e) {
    const std::string error = std::string("camera reports an unusable ") + e.what();
    // At start there is nothing to fall back on; later the last good range stays.
    if (!space_) throw hdr_stereo_ros::ParameterError(error);
    ROS_ERROR_THROTTLE(10.0, "camera_node: %s; keeping the previous exposure range", error.c_str());
  }
}

void CameraDriver::onReconfigure(CameraConfig& config, uint32_t /*level*/) {
  if (!scheduler_) return;
  try {
    const std::string error = reconfigureError(config);
    if (!error.empty()) throw std::invalid_argument(error);
    scheduler_->configure(schedulerConfig(config, response_delay_s_, responseDelayKnown()));
    applyMode();
    last_good_config_ = config;
  } catch (const std::invalid_argument& e) {
    // Reverted: the server then shows what is in use, and the next change
    // starts from it instead of carrying the rejected value along.
    ROS_ERROR("camera_node: reconfigure rejected, previous settings kept: %s", e.what());
    config = last_good_config_;
  }
}

void CameraDriver::applyMode() {
  // On a real camera, auto mode is the camera's own auto exposure.
  const bool want_camera_auto = backend_.dc1394 && scheduler_->config().mode == ExposureMode::kAuto;
  bool switched = true;
  if (want_camera_auto && !camera_auto_) {
    std::string error;
    switched = backend_.dc1394->setCameraAutoExposure(&error);
    // Refused (no auto mode): the scheduler's own auto exposure commands instead.
    if (!switched) ROS_WARN("camera_node: camera auto exposure refused: %s", error.c_str());
  }
  camera_auto_ = want_camera_auto && switched;
}

ros::Time CameraDriver::rosStamp(double stamp_s) {
  if (!stamp_offset_s_) {
    if (!backend_.simulated) {
      stamp_offset_s_ = 0.0;  // the backend stamps with the wall clock
    } else if (publish_clock_) {
      // Scene time starts at clock_start (not 0: ROS reads time 0 as "unset").
      stamp_offset_s_ = clock_start_s_;
    } else {
      stamp_offset_s_ = ros::WallTime::now().toSec() - stamp_s;
    }
  }
  return ros::Time(stamp_s + *stamp_offset_s_);
}

double CameraDriver::sceneStamp(const ros::Time& stamp) const {
  return stamp.toSec() - stamp_offset_s_.value_or(0.0);
}

void CameraDriver::awaitStereoNode() {
  // The simulator can wait for its consumers, so that even the first probe's
  // frames reach the stereo node: a publisher of disparity_stats and
  // subscribers of both eyes' images and infos.
  if (!backend_.simulated || wait_for_stereo_s_ <= 0.0) return;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait_for_stereo_s_);
  auto connected = [this] {
    const auto images = [](const image_transport::Publisher& raw,
                           const image_transport::Publisher& rect) {
      return raw.getNumSubscribers() + (rect ? rect.getNumSubscribers() : 0) > 0;
    };
    return stats_sub_.getNumPublishers() > 0 && images(left_raw_pub_, left_rect_pub_) &&
           images(right_raw_pub_, right_rect_pub_) && left_info_pub_.getNumSubscribers() > 0 &&
           right_info_pub_.getNumSubscribers() > 0;
  };
  for (int waited = 0; running() && !connected(); ++waited) {
    // Sim-time nodes started meanwhile (rosbag record) see valid time: the
    // scene's start, which the first frame then carries (10 Hz).
    if (publish_clock_ && waited % 10 == 0) {
      rosgraph_msgs::Clock clock;
      clock.clock = ros::Time(clock_start_s_);
      clock_pub_.publish(clock);
    }
    if (ros::WallTime::now() > deadline) {
      ROS_WARN("camera_node: no stereo node connected within %.1f s (~wait_for_stereo); starting",
               wait_for_stereo_s_);
      return;
    }
    ros::WallDuration(0.01).sleep();
    spinCallbacks();
  }
  // Connections complete one topic at a time; give the last ones a moment.
  ros::WallDuration(0.5).sleep();
  spinCallbacks();
}

void CameraDriver::spinCallbacks() {
  // ros::spinOnce() for the node; the nodelet gives nh and pnh its own queue,
  // which only this thread serves (the driver is single-threaded).
  auto* queue = dynamic_cast<ros::CallbackQueue*>(nh_.getCallbackQueue());
  if (queue) queue->callAvailable(ros::WallDuration());
}

void CameraDriver::spin() {
  awaitStereoNode();
  while (running()) step();
}

void CameraDriver::step() {
  hdr_stereo::camera::StereoFrame frame;
  std::string error;
  if (!backend_.camera->grab(&frame, &error)) {
    ++grab_failures_;
    last_error_ = error;
    ROS_ERROR_THROTTLE(5.0, "camera_node (%s): %s", backend_name_.c_str(), error.c_str());
    spinCallbacks();
    onGrabFailed();
    return;
  }
  last_error_.clear();
  onGrabbed(frame);
  adoptMeasuredDelay();
  ++frames_;
  refreshExposureSpace();
  expected_rate_hz_ = 1.0 / backend_.camera->framePeriod();  // hardware: the rate read back
  // A camera that refused its auto exposure on opening: the scheduler's own then.
  if (camera_auto_ && !backend_.dc1394->cameraAutoExposure()) camera_auto_ = false;

  const double mean_level = scheduler_->config().mode == ExposureMode::kAuto && !frame.left.empty()
                                ? cv::mean(frame.left)[0] / 255.0
                                : 0.0;
  auto plan = scheduler_->onFrame(frame.stamp_s, mean_level);
  checkExposureTaken(frame, &plan);
  const ros::Time stamp = rosStamp(frame.stamp_s);
  if (publish_clock_) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  publishFrame(frame, plan, stamp);
  if (plan.command && !camera_auto_) {
    backend_.camera->commandExposure(space_->toExposure(*plan.command));
  }
  frame_rate_->tick();
  spinCallbacks();
  if (plan.frame.sample_index >= 0) awaitProbeStats(frame.stamp_s);
  publishProbeResult(stamp);
  diagnostics_.update();
  pace(frame.stamp_s);
}

bool CameraDriver::responseDelayKnown() const {
  return response_delay_source_ != hdr_stereo::ExposureInfo::DELAY_ASSUMED;
}

void CameraDriver::adoptMeasuredDelay() {
  // The dc1394 backend measures SHUTTER's and GAIN's delays on its first
  // opening; once both are found, the scheduler labels frames (and steps
  // adaptive probes) by them. The scheduler counts the delay from the stamp
  // of the frame a command followed, as the backend does: the later
  // feature's delay, in frame periods (the rate read back).
  if (!backend_.dc1394 || response_delay_source_ == hdr_stereo::ExposureInfo::DELAY_MEASURED) {
    return;
  }
  const auto& status = backend_.dc1394->status();
  if (!status.delays_measured) return;
  response_delay_s_ = std::max(status.shutter_delay_frames, status.gain_delay_frames) *
                      backend_.camera->framePeriod();
  response_delay_source_ = hdr_stereo::ExposureInfo::DELAY_MEASURED;
  scheduler_->configure(schedulerConfig(last_good_config_, response_delay_s_, true));
  ROS_INFO("camera_node: response delay measured (%s): %.3f s, exposure labels and probes use it",
           status.delay_measurement.c_str(), response_delay_s_);
}

void CameraDriver::onGrabFailed() {
  if (!outage_) {
    // A stall or a lost camera begins: said at once, not at the next period.
    outage_ = true;
    ++outages_;
    outage_start_ = ros::WallTime::now();
    outage_failures_ = 0;
    diagnostics_.force_update();
  }
  ++outage_failures_;
  // The camera closed to be reopened: said at once too.
  const auto* recovery = backend_.camera->recovery();
  const bool reopening = recovery && recovery->reopening();
  if (reopening && !was_reopening_) diagnostics_.force_update();
  was_reopening_ = reopening;
  // Scene time passes while the simulated camera fails (a stall, a
  // disconnect): /clock goes on with it, so sim-time nodes do not freeze.
  if (publish_clock_ && backend_.sim_faults && stamp_offset_s_) {
    const auto& simulator = backend_.sim_faults->simulator();
    rosgraph_msgs::Clock clock;
    clock.clock = rosStamp(simulator.nextFrameTime() - simulator.framePeriod());
    clock_pub_.publish(clock);
  }
  diagnostics_.update();
}

void CameraDriver::onGrabbed(const hdr_stereo::camera::StereoFrame& frame) {
  // Frames that never came (dropped, lost in a stall) show as a gap in the
  // backend's frame numbers.
  if (last_sequence_ && frame.sequence > *last_sequence_ + 1) {
    frames_missing_ += frame.sequence - *last_sequence_ - 1;
  }
  last_sequence_ = frame.sequence;
  was_reopening_ = false;
  if (!outage_) return;
  outage_ = false;
  const auto* recovery = backend_.camera->recovery();
  const std::string reopened =
      recovery && recovery->reopens() > 0
          ? "; reopened " + std::to_string(recovery->reopens()) + " time(s) so far"
          : "";
  ROS_WARN("camera_node (%s): frames again after %llu failed grab(s) over %.2f s (wall)%s",
           backend_name_.c_str(), static_cast<unsigned long long>(outage_failures_),
           (ros::WallTime::now() - outage_start_).toSec(), reopened.c_str());
  diagnostics_.force_update();
}

void CameraDriver::checkExposureTaken(const hdr_stereo::camera::StereoFrame& frame,
                                      hdr_stereo::exposure::FramePlan* plan) {
  // Only where the backend knows the exposure exactly (the simulator): a
  // camera's read-back is rounded to its registers' steps.
  if (!backend_.simulated || !frame.true_exposure || !plan->frame.effective_setting) return;
  const double shown = space_->toSetting(*frame.true_exposure);
  if (std::abs(shown - *plan->frame.effective_setting) <= kSameSetting) return;
  ++frames_not_at_command_;
  ROS_WARN_THROTTLE(5.0,
                    "camera_node (%s): frame %.3f exposed at setting %.2f, not the %.2f commanded "
                    "(the camera did not take a command); labelled with %.2f, command sent again",
                    backend_name_.c_str(), frame.stamp_s, shown, *plan->frame.effective_setting,
                    shown);
  scheduler_->onExposureNotTaken(frame.stamp_s, shown, plan);
}

void CameraDriver::publishFrame(const hdr_stereo::camera::StereoFrame& frame,
                                const hdr_stereo::exposure::FramePlan& plan,
                                const ros::Time& stamp) {
  std_msgs::Header header;
  header.stamp = stamp;
  header.frame_id = frame_id_;
  header.seq = static_cast<uint32_t>(frame.sequence);

  if (rig_tf_ && frame.world_from_camera) rig_tf_->publishPose(*frame.world_from_camera, stamp);

  // The backend's truth (simulator) or inference; else the scheduler's.
  const double effective =
      frame.true_exposure
          ? space_->toSetting(*frame.true_exposure)
          : plan.frame.effective_setting.value_or(plan.frame.commanded_setting.value_or(0.0));
  hdr_stereo::ExposureInfo info = toExposureInfo(plan.frame, effective, *space_);
  info.limits_mode = toLimitsMode(scheduler_->config().limits);
  info.response_delay_s = scheduler_->config().response_delay_s;
  info.response_delay_source = response_delay_source_;
  info.header = header;
  exposure_info_pub_.publish(info);

  const auto left = toImage(frame.left, header);
  const auto right = toImage(frame.right, header);
  left_raw_pub_.publish(left);
  right_raw_pub_.publish(right);
  if (publish_rect_) {
    left_rect_pub_.publish(left);
    right_rect_pub_.publish(right);
  }
  left_info_pub_.publish(camera_info_->left(stamp, frame.left.cols, frame.left.rows));
  right_info_pub_.publish(camera_info_->right(stamp, frame.right.cols, frame.right.rows));
}

void CameraDriver::awaitProbeStats(double stamp_s) {
  // Only a simulated camera can wait; and only for a stereo node that is there.
  if (!backend_.simulated || !wait_for_probe_stats_ || stats_sub_.getNumPublishers() == 0) return;
  // Once a wait has timed out, the stereo node is connected but silent (it
  // drops every pair, or pairs none): one frame period per probe frame then,
  // until its disparity_stats come again, not ~stats_wait_timeout each time.
  const double timeout_s = stats_silent_
                               ? std::min(stats_wait_timeout_s_, backend_.camera->framePeriod())
                               : stats_wait_timeout_s_;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (running() && scheduler_->awaitingValidCount(stamp_s)) {
    if (ros::WallTime::now() > deadline) {
      ++stats_waits_timed_out_;
      if (!stats_silent_) {
        ROS_WARN(
            "camera_node: no disparity_stats for probe frame %.3f within %.1f s (wall); "
            "waiting at most a frame period per probe frame until they come again",
            stamp_s, stats_wait_timeout_s_);
      }
      stats_silent_ = true;
      break;
    }
    ros::WallDuration(0.001).sleep();
    spinCallbacks();
  }
  // The pause is not the camera's: do not catch up on it.
  pace_scene_s_.reset();
}

void CameraDriver::publishProbeResult(const ros::Time& stamp) {
  const auto result = scheduler_->takeProbeResult();
  if (!result) return;
  hdr_stereo::ExposureLimits message = toExposureLimits(*result);
  message.limits_mode = hdr_stereo::exposure::limitsModeName(scheduler_->config().limits);
  message.header.stamp = stamp;
  message.header.frame_id = frame_id_;
  exposure_limits_pub_.publish(message);
  if (!result->limits_updated) {
    ++probes_kept_;
    // Without a stereo node nothing can be measured: a camera run alone (for
    // calibration, or recording) keeps its settings, as it should.
    if (stats_sub_.getNumPublishers() > 0) {
      ROS_WARN("camera_node: limit probe: %s", result->status.c_str());
    } else {
      ROS_INFO_ONCE("camera_node: limit probe: no disparity_stats publisher (no stereo node): %s",
                    result->status.c_str());
    }
  } else {
    result->fell_back_to_full_range ? ++probes_full_range_ : ++probes_updated_;
    ROS_DEBUG("camera_node: limit probe: %s", result->status.c_str());
  }
  last_probe_status_ = result->status;
}

void CameraDriver::pace(double stamp_s) {
  if (!backend_.simulated || rate_factor_ <= 0.0) return;
  const ros::WallTime now = ros::WallTime::now();
  if (!pace_scene_s_) {
    pace_scene_s_ = stamp_s;
    pace_wall_ = now;
  }
  // The next frame is due one frame period (scaled) after this one.
  const double due = (stamp_s - *pace_scene_s_ + backend_.camera->framePeriod()) / rate_factor_;
  const ros::WallTime when = pace_wall_ + ros::WallDuration(due);
  if (when > now) {
    (when - now).sleep();
  } else if ((now - when).toSec() > 2.0 * backend_.camera->framePeriod() / rate_factor_) {
    pace_scene_s_.reset();  // fell behind: run on at the rate from here, no burst
  }
}

void CameraDriver::onDisparityStats(const hdr_stereo::DisparityStats::ConstPtr& stats) {
  stats_silent_ = false;
  std::string error;
  const auto mask = hdr_stereo_ros::validMaskOf(*stats, &error);
  if (!error.empty()) ROS_ERROR_THROTTLE(5.0, "camera_node: %s; mask not used", error.c_str());
  scheduler_->onValidity(sceneStamp(stats->header.stamp), stats->valid_count,
                         mask ? &*mask : nullptr);
}

void CameraDriver::diagnoseCamera(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // One wording for every backend's faults (capture_recovery.h): what failed,
  // that the camera is being reopened, and after recovery how often it was.
  const auto* recovery = backend_.camera->recovery();
  const int reopens = recovery ? recovery->reopens() : 0;
  const uint64_t not_taken = static_cast<uint64_t>(scheduler_->commandsNotTaken());
  if (!last_error_.empty()) {
    const bool reopening = recovery && recovery->reopening();
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   (reopening ? "camera lost, reconnecting: " : "no frame: ") + last_error_);
  } else if (frames_missing_ > frames_missing_reported_ || not_taken > not_taken_reported_) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "capturing; since the last report %llu frame(s) missing, %llu exposure "
                    "command(s) not taken (sent again)",
                    static_cast<unsigned long long>(frames_missing_ - frames_missing_reported_),
                    static_cast<unsigned long long>(not_taken - not_taken_reported_));
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   reopens == 0 ? std::string("capturing")
                                : "capturing; recovered after " + std::to_string(reopens) +
                                      " reopen(s), last because: " + recovery->lastReopenCause());
  }
  frames_missing_reported_ = frames_missing_;
  not_taken_reported_ = not_taken;
  status.add("backend", backend_name_);
  status.add("frames", frames_);
  status.add("failed grabs", grab_failures_);
  status.add("frames missing (gaps in the frame numbers)", frames_missing_);
  status.add("stalls (runs of failed grabs)", outages_);
  status.add("exposure commands not taken (sent again)", not_taken);
  status.add("frames not at their commanded exposure (relabelled)", frames_not_at_command_);
  if (recovery) {
    status.add("reopens", reopens);
    status.add("last reopen cause", recovery->lastReopenCause());
    status.add("max consecutive failures", recovery->maxConsecutiveFailures());
    status.add("retry period [s]", recovery->retryPeriod());
  }
  if (backend_.sim_faults) {
    const auto& injected = backend_.sim_faults->injected();
    status.add("injected: dropped frames", injected.dropped_frames);
    status.add("injected: stalled grabs", injected.stalled_grabs);
    status.add("injected: disconnected grabs", injected.disconnected_grabs);
    status.add("injected: failed exposure commands", injected.failed_exposure_commands);
    status.add("capture timeout [s]", backend_.sim_faults->captureTimeout());
  }
  if (backend_.dc1394) {
    const auto& dc1394 = backend_.dc1394->status();
    status.add("frames dropped to keep the eyes in step", dc1394.frames_dropped);
    status.add("frame rate read back [Hz]", dc1394.frame_rate_hz);
    if (!dc1394.frame_rate_note.empty()) status.add("frame rate", dc1394.frame_rate_note);
    status.add("frame period measured [s]", dc1394.measured_period_s);
    if (!dc1394.format7_packets.empty()) status.add("format7 packets", dc1394.format7_packets);
    status.add("eye offset, right - left [ms]", dc1394.eye_offset_s * 1e3);
    status.add("frames behind (already in the ring)", dc1394.frames_behind);
    status.add("corrupt frames (embedded counter)", dc1394.corrupt_frames);
    status.add("last corrupt frame", dc1394.last_corrupt_frame);
    status.add("shutter delay [frames]", dc1394.shutter_delay_frames);
    status.add("gain delay [frames]", dc1394.gain_delay_frames);
    status.add("delay measurement", dc1394.delay_measurement);
    status.add("exposure writes not taken", dc1394.exposure_mismatches);
    status.add("last exposure write not taken", dc1394.last_exposure_mismatch);
    status.add("camera auto exposure refused", dc1394.auto_exposure_error);
    status.add("exposure embedded in frames", dc1394.embedded_exposure);
    status.add("little-endian pixels", dc1394.little_endian);
    status.add("bayer", dc1394.bayer.empty() ? "none" : dc1394.bayer);
    status.add("capture timeout [s]", backend_.dc1394->captureTimeout());
  }
}

void CameraDriver::diagnoseExposure(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const auto& limits = scheduler_->limits();
  const auto level = probes_kept_ > 0 || stats_waits_timed_out_ > 0
                         ? diagnostic_msgs::DiagnosticStatus::WARN
                         : diagnostic_msgs::DiagnosticStatus::OK;
  status.summary(level, last_probe_status_.empty() ? "no probe finished yet" : last_probe_status_);
  status.add("mode", hdr_stereo::exposure::exposureModeName(scheduler_->config().mode));
  status.add("limits", hdr_stereo::exposure::limitsModeName(scheduler_->config().limits));
  status.add("response delay [s]", scheduler_->config().response_delay_s);
  status.add("response delay", response_delay_source_ == hdr_stereo::ExposureInfo::DELAY_MEASURED
                                   ? "measured"
                               : responseDelayKnown() ? "known"
                                                      : "assumed (settle time)");
  status.add("probes on a drop of N", scheduler_->reprobesOnDrop());
  status.add("probes restarted (frames missing)", scheduler_->probeRestarts());
  status.add("limit min", limits.min);
  status.add("limit max", limits.max);
  status.add("probes updated", probes_updated_);
  status.add("probes kept (N missing)", probes_kept_);
  status.add("probes fell back to full range", probes_full_range_);
  status.add("probe N waits timed out", stats_waits_timed_out_);
  status.add("camera auto exposure", camera_auto_);
}

}  // namespace hdr_stereo_ros
