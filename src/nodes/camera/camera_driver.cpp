#include "camera_driver.h"

#include <cv_bridge/cv_bridge.h>
#include <ros/callback_queue.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>

#include "exposure_messages.h"
#include "hdr_stereo/camera/feature_delay_line.h"
#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/metering.h"
#include "hdr_stereo/exposure/scheduler_config.h"
#include "hdr_stereo/ros/exposure_feedback.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {
namespace {

using hdr_stereo::CameraConfig;
using hdr_stereo::common::enumNameList;
using hdr_stereo::common::unknownEnumMessage;
using hdr_stereo::exposure::ExposureMode;
using hdr_stereo::exposure::kCyclePatternNames;
using hdr_stereo::exposure::kExposureModeNames;
using hdr_stereo::exposure::kLimitsModeNames;
using hdr_stereo::exposure::kMeteringNames;

// The start values of cfg/Camera.cfg's parameters, each checked against the
// range declared there (the one place the ranges live).
CameraConfig startConfig(const ros::NodeHandle& pnh) {
  using hdr_stereo_ros::boundedParam;
  const CameraConfig d = CameraConfig::__getDefault__();
  const CameraConfig lo = CameraConfig::__getMin__();
  const CameraConfig hi = CameraConfig::__getMax__();
  CameraConfig c = d;
  c.mode = hdr_stereo_ros::choiceParam(pnh, "mode", d.mode, enumNameList(kExposureModeNames));
  c.pattern =
      hdr_stereo_ros::choiceParam(pnh, "pattern", d.pattern, enumNameList(kCyclePatternNames));
  c.limits = hdr_stereo_ros::choiceParam(pnh, "limits", d.limits, enumNameList(kLimitsModeNames));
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
  c.auto_metering = hdr_stereo_ros::choiceParam(pnh, "auto_metering", d.auto_metering,
                                                enumNameList(kMeteringNames));
  return c;
}

// What is wrong with a reconfigure request, "" if nothing: a number outside
// its cfg range (NaN passes dynamic_reconfigure's clamp), a mode or pattern
// that is not one of the cfg's choices (the string edit_method is not enforced).
std::string reconfigureError(const CameraConfig& c) {
  if (!hdr_stereo::exposure::parseExposureMode(c.mode)) {
    return unknownEnumMessage(kExposureModeNames, "mode", c.mode);
  }
  if (!hdr_stereo::exposure::parseCyclePattern(c.pattern)) {
    return unknownEnumMessage(kCyclePatternNames, "pattern", c.pattern);
  }
  if (!hdr_stereo::exposure::parseMetering(c.auto_metering)) {
    return unknownEnumMessage(kMeteringNames, "auto_metering", c.auto_metering);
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
  s.auto_metering = hdr_stereo::exposure::parseMetering(c.auto_metering)
                        .value_or(hdr_stereo::exposure::Metering::kAverage);
  return s;
}

bool sameRange(const hdr_stereo::camera::ExposureRange& a,
               const hdr_stereo::camera::ExposureRange& b) {
  return a.shutter_min_s == b.shutter_min_s && a.shutter_max_s == b.shutter_max_s &&
         a.gain_min_db == b.gain_min_db && a.gain_max_db == b.gain_max_db &&
         a.shutter_raw_min == b.shutter_raw_min && a.shutter_raw_max == b.shutter_raw_max &&
         a.gain_raw_min == b.gain_raw_min && a.gain_raw_max == b.gain_raw_max;
}

sensor_msgs::ImagePtr toImage(const cv::Mat& image, const std_msgs::Header& header) {
  return cv_bridge::CvImage(header, "mono8", image).toImageMsg();
}

}  // namespace

CameraDriver::CameraDriver(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                           Dc1394BackendMaker make_dc1394)
    : nh_(nh), pnh_(pnh), image_transport_(nh) {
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
  const SimClock::Params clock = SimClock::readParams(pnh_, simulated);

  backend_ = simulated     ? makeSimBackend(pnh_, clock.rate_factor)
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
  clock_ = std::make_unique<SimClock>(
      nh_, clock, [this] { spinCallbacks(); }, [this] { return running(); });
  stats_sub_ = nh_.subscribe("disparity_stats", 50, &CameraDriver::onDisparityStats, this);

  // The server reads the (already checked) start values and calls back once.
  last_good_config_ = start;
  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<CameraConfig>>(pnh_);
  reconfigure_->setCallback(
      [this](CameraConfig& config, uint32_t level) { onReconfigure(config, level); });

  const double rate_hz = 1.0 / backend_.camera->framePeriod();
  diagnostics_ = std::make_unique<CameraDiagnostics>(nh_, pnh_, backend_name_, backend_,
                                                     *scheduler_, *clock_, rate_hz);
  diagnostics_->setResponseDelaySource(response_delay_source_);
  diagnostics_->setCameraAuto(camera_auto_);
  ROS_INFO("camera_node: backend %s (%s), %dx%d at %.3g Hz, mode %s", backend_name_.c_str(),
           backend_.hardware_id.c_str(), model.width, model.height, rate_hz, start.mode.c_str());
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
  if (diagnostics_) diagnostics_->setCameraAuto(camera_auto_);
}

bool CameraDriver::stereoNodeConnected() const {
  const auto images = [](const image_transport::Publisher& raw,
                         const image_transport::Publisher& rect) {
    return raw.getNumSubscribers() + (rect ? rect.getNumSubscribers() : 0) > 0;
  };
  return stats_sub_.getNumPublishers() > 0 && images(left_raw_pub_, left_rect_pub_) &&
         images(right_raw_pub_, right_rect_pub_) && left_info_pub_.getNumSubscribers() > 0 &&
         right_info_pub_.getNumSubscribers() > 0;
}

void CameraDriver::spinCallbacks() {
  // ros::spinOnce() for the node; the nodelet gives nh and pnh its own queue,
  // which only this thread serves (the driver is single-threaded).
  auto* queue = dynamic_cast<ros::CallbackQueue*>(nh_.getCallbackQueue());
  if (queue) queue->callAvailable(ros::WallDuration());
}

void CameraDriver::spin() {
  clock_->awaitStereoNode([this] { return stereoNodeConnected(); });
  while (running()) step();
}

void CameraDriver::step() {
  hdr_stereo::camera::StereoFrame frame;
  std::string error;
  if (!backend_.camera->grab(&frame, &error)) {
    ROS_ERROR_THROTTLE(5.0, "camera_node (%s): %s", backend_name_.c_str(), error.c_str());
    spinCallbacks();
    onGrabFailed(error);
    return;
  }
  diagnostics_->onGrabbed(frame);
  adoptMeasuredDelay();
  refreshExposureSpace();
  // Hardware: the rate read back.
  diagnostics_->setExpectedRate(1.0 / backend_.camera->framePeriod());
  // A camera that refused its auto exposure on opening: the scheduler's own then.
  if (camera_auto_ && !backend_.dc1394->cameraAutoExposure()) {
    camera_auto_ = false;
    diagnostics_->setCameraAuto(false);
  }

  const cv::Mat& left = frame.left;
  double mean_level = 0.0;
  if (scheduler_->config().mode == ExposureMode::kAuto && !left.empty()) {
    mean_level = left.type() == CV_8UC1 ? hdr_stereo::exposure::meteredLevel(
                                              left.data, left.cols, left.rows, left.step,
                                              scheduler_->config().auto_metering)
                                        : cv::mean(left)[0] / 255.0;
  }
  auto plan = scheduler_->onFrame(frame.stamp_s, mean_level);
  const auto shown = checkExposureTaken(frame, &plan);
  const ros::Time stamp = clock_->rosStamp(frame.stamp_s);
  clock_->publishClock(stamp);
  publishFrame(frame, plan, shown, stamp);
  if (!camera_auto_) commandExposure(plan.command);
  diagnostics_->tick();
  spinCallbacks();
  if (plan.frame.sample_index >= 0) {
    clock_->awaitProbeStats(
        frame.stamp_s, backend_.camera->framePeriod(), stats_sub_.getNumPublishers() > 0,
        [this](double stamp_s) { return scheduler_->awaitingValidCount(stamp_s); });
  }
  publishProbeResult(stamp);
  diagnostics_->update();
  clock_->pace(frame.stamp_s, backend_.camera->framePeriod());
}

void CameraDriver::commandExposure(const std::optional<double>& setting) {
  const auto command =
      setting ? std::optional<hdr_stereo::camera::Exposure>(space_->toExposure(*setting))
              : std::nullopt;
  if (!backend_.dc1394) {
    if (command) backend_.camera->commandExposure(*command);
    return;
  }
  // IIDC cameras whose SHUTTER and GAIN take effect on different frames
  // (delays measured or configured): the faster feature is written later,
  // so that each frame shows one command (feature_delay_line.h), and the
  // frames labelled by the later delay are at their label.
  const auto& status = backend_.dc1394->status();
  delay_line_.setDelays(status.shutter_delay_frames, status.gain_delay_frames);
  if (const auto write = delay_line_.onFrame(command)) backend_.camera->commandExposure(*write);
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
  diagnostics_->setResponseDelaySource(response_delay_source_);
  scheduler_->configure(schedulerConfig(last_good_config_, response_delay_s_, true));
  ROS_INFO("camera_node: response delay measured (%s): %.3f s, exposure labels and probes use it",
           status.delay_measurement.c_str(), response_delay_s_);
}

void CameraDriver::onGrabFailed(const std::string& error) {
  diagnostics_->onGrabFailed(error);
  // Scene time passes while the simulated camera fails (a stall, a
  // disconnect): /clock goes on with it, so sim-time nodes do not freeze.
  if (backend_.sim_faults && clock_->started()) {
    const auto& simulator = backend_.sim_faults->simulator();
    clock_->publishClock(clock_->rosStamp(simulator.nextFrameTime() - simulator.framePeriod()));
  }
  diagnostics_->update();
}

hdr_stereo::exposure::FrameExposure CameraDriver::checkExposureTaken(
    const hdr_stereo::camera::StereoFrame& frame, hdr_stereo::exposure::FramePlan* plan) {
  // Mid-transition frames on any backend that reports the applied exposure;
  // a frame at another setting than its label only where the backend knows
  // it exactly (the simulator): a camera's read-back is rounded to its
  // registers' steps.
  bool not_taken = false;
  const auto shown = hdr_stereo::exposure::labelByFrameExposure(
      frame, *space_, backend_.simulated, scheduler_.get(), plan, &not_taken, &levels_);
  if (shown.by_levels) diagnostics_->onEyesComparedByLevels();
  if (shown.transition != hdr_stereo::exposure::ExposureTransition::kNone) {
    diagnostics_->onTransition(hdr_stereo::exposure::transitionName(shown.transition),
                               shown.by_levels);
  }
  if (!not_taken) return shown;
  diagnostics_->onExposureNotTaken();
  ROS_WARN_THROTTLE(5.0,
                    "camera_node (%s): frame %.3f exposed at setting %.2f, not the one commanded "
                    "(the camera did not take a command); labelled with it, command sent again",
                    backend_name_.c_str(), frame.stamp_s, *shown.left_setting);
  return shown;
}

void CameraDriver::publishFrame(const hdr_stereo::camera::StereoFrame& frame,
                                const hdr_stereo::exposure::FramePlan& plan,
                                const hdr_stereo::exposure::FrameExposure& shown,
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
  info.right_effective_setting = shown.right_setting.value_or(effective);
  info.transition = toTransition(shown.transition);
  if (frame.true_exposure && info.transition != hdr_stereo::ExposureInfo::TRANSITION_NONE) {
    // Off the space's curve: the shutter and gain the left eye really had.
    info.shutter_s = frame.true_exposure->shutter_s;
    info.gain_db = frame.true_exposure->gain_db;
    const auto raw = space_->toRaw(*frame.true_exposure);
    info.shutter_raw = raw.shutter;
    info.gain_raw = raw.gain;
  }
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

void CameraDriver::publishProbeResult(const ros::Time& stamp) {
  const auto result = scheduler_->takeProbeResult();
  if (!result) return;
  hdr_stereo::ExposureLimits message = toExposureLimits(*result);
  message.limits_mode = hdr_stereo::exposure::limitsModeName(scheduler_->config().limits);
  message.header.stamp = stamp;
  message.header.frame_id = frame_id_;
  exposure_limits_pub_.publish(message);
  diagnostics_->onProbeResult(*result, stats_sub_.getNumPublishers() > 0);
}

void CameraDriver::onDisparityStats(const hdr_stereo::DisparityStats::ConstPtr& stats) {
  clock_->onStats();
  std::string error;
  const auto mask = hdr_stereo_ros::validMaskOf(*stats, &error);
  if (!error.empty()) ROS_ERROR_THROTTLE(5.0, "camera_node: %s; mask not used", error.c_str());
  scheduler_->onValidity(clock_->sceneStamp(stats->header.stamp), stats->valid_count,
                         mask ? &*mask : nullptr);
}

}  // namespace hdr_stereo_ros
