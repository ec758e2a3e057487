#include "stereo.h"

#include <chrono>
#include <cstdio>

#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/exposure_feedback.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/ros/stereo_config.h"
#include "hdr_stereo/ros/stereo_conversion.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo_ros {

namespace {

constexpr double kDropLogPeriodS = 5.0;
constexpr size_t kExposureMemory = 100;  // ExposureInfos kept for matching stamps

}  // namespace

Stereo::Stereo(ros::NodeHandle nh, ros::NodeHandle pnh)
    // Every start parameter is checked before the dynamic_reconfigure server
    // exists: the server would clamp out-of-range values silently and write
    // the clamped value over the user's on the parameter server.
    : params_(readStereoNodeParams(pnh)),
      merger_(params_.merge_frames),
      exposures_(kExposureMemory),
      drops_(kDropLogPeriodS),
      output_(nh, params_.confidence_encoding, params_.cloud_confidence) {
  hdr_stereo::StereoConfig config = startStereoConfig(pnh);
  matcher_.setParams(toMatcherParams(config, params_.threads));
  last_good_config_ = config;

  reconfigure_ = std::make_unique<dynamic_reconfigure::Server<hdr_stereo::StereoConfig>>(
      reconfigure_mutex_, pnh);
  {
    std::lock_guard<boost::recursive_mutex> lock(reconfigure_mutex_);
    reconfigure_->updateConfig(config);
  }
  reconfigure_->setCallback([this](hdr_stereo::StereoConfig& c, uint32_t) { reconfigure(c); });

  exposure_sub_ = nh.subscribe<hdr_stereo::ExposureInfo>(
      "exposure_info", 50, [this](const hdr_stereo::ExposureInfoConstPtr& info) {
        // A NaN or out-of-range number would be copied into disparity_stats.
        const std::string error = exposureInfoError(*info);
        if (!error.empty()) {
          ROS_WARN_THROTTLE(5.0, "stereo_node: exposure_info at stamp %.6f refused: %s",
                            info->header.stamp.toSec(), error.c_str());
          return;
        }
        exposures_.remember(info);
      });
  diagnostics_ = std::make_unique<StereoDiagnostics>(nh, pnh, drops_, [this] {
    StereoDiagnostics::Counts counts;
    // Called from start() on, when input_ exists.
    counts.pairs = input_->pairs();
    for (int i = 0; i < 4; ++i) counts.inputs[i] = input_->received(i);
    counts.disparities = output_.disparitiesPublished();
    return counts;
  });
  // Last: pairs may arrive from here on (a nodelet manager's threads run
  // callbacks while the nodelet is still being constructed).
  input_ = std::make_unique<StereoPairInput>(
      nh, pnh, params_,
      [this](const auto& left, const auto& left_info, const auto& right, const auto& right_info) {
        match(left, left_info, right, right_info);
      },
      [this](const std::string& reason, const std::string& what, bool expected) {
        expected ? drops_.skip(reason, what) : drops_.report(reason, what);
      });
  diagnostics_->start();
  ROS_INFO("stereo_node: matching %s pairs (%s sync), window %d, disparities %d..%d, %s SAD kernel",
           params_.imageTopic().c_str(), params_.approximate_sync ? "approximate" : "exact",
           config.correlation_window_size, config.min_disparity,
           config.min_disparity + config.disparity_range - 1,
           hdr_stereo::stereo::sadKernelName(matcher_.sadKernel()));
}

void Stereo::reconfigure(hdr_stereo::StereoConfig& config) {
  const std::string changes = sanitizeStereoConfig(config);
  if (!changes.empty())
    ROS_WARN("stereo_node: reconfigure adjusted to the nearest accepted values: %s",
             changes.c_str());
  try {
    std::lock_guard<std::mutex> lock(matcher_mutex_);
    matcher_.setParams(toMatcherParams(config, params_.threads));
    last_good_config_ = config;
  } catch (const std::invalid_argument& error) {
    // Reverted, so that the server (and dynparam get) shows what is in use
    // and the next change starts from a good config, not the rejected one.
    ROS_ERROR("stereo_node: reconfigure rejected, previous parameters kept: %s", error.what());
    config = last_good_config_;
  }
}

cv::Mat Stereo::prepare(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                        hdr_stereo::stereo::Rectifier& rectifier) const {
  const auto [width, height] = imageSizeOf(info);  // binning and ROI applied
  if (image.width != width || image.height != height) {
    throw ImageError("image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                     " differs from its camera_info's " + std::to_string(width) + "x" +
                     std::to_string(height) + cameraInfoSizeNote(info));
  }
  cv::Mat grey = toMono8(image);  // a view of the message's data for mono8
  if (!params_.rectify) return grey;
  rectifier.setCalibration(toEyeCalibration(info));
  cv::Mat rectified;
  rectifier.rectify(grey, rectified);
  return rectified;
}

void Stereo::dropEyesApart(const hdr_stereo::ExposureInfo& exposure,
                           const sensor_msgs::CameraInfo& left_info,
                           const sensor_msgs::CameraInfo& right_info) {
  char what[160];
  std::snprintf(what, sizeof(what), "eyes exposed at settings %.2f and %.2f",
                exposure.effective_setting, exposure.right_effective_setting);
  drops_.skip("eyes_apart", what);
  // Its place in its exposure set is lost: the set completes without it.
  if (!output_.wantsMerge()) return;
  try {
    const hdr_stereo::stereo::MergeTag tag = mergeTagOf(&exposure);
    if (tag.kind != hdr_stereo::stereo::MergeTag::Kind::kLost || !merger_.lose(tag)) return;
    hdr_stereo::stereo::MatcherParams params;
    {
      std::lock_guard<std::mutex> lock(matcher_mutex_);
      params = matcher_.params();
    }
    output_.publishMerged(merger_.merged(), fromCameraInfo(left_info, right_info), params,
                          left_info.header, principalPointOffset(left_info, right_info));
  } catch (const std::exception& error) {
    ROS_WARN_THROTTLE(5.0, "stereo_node: frame not merged: %s", error.what());
  }
}

void Stereo::match(const sensor_msgs::ImageConstPtr& left_msg,
                   const sensor_msgs::CameraInfoConstPtr& left_info,
                   const sensor_msgs::ImageConstPtr& right_msg,
                   const sensor_msgs::CameraInfoConstPtr& right_info) {
  // A pair whose eyes were exposed apart (one eye took an exposure command a
  // frame before the other) is not matched: SAD compares grey levels, and
  // the eyes' levels differ by a bracket step (doc/exposure.md, "Exposure
  // transitions", the measurement that decided dropping over compensating).
  auto exposure = exposures_.at(left_info->header.stamp);
  if (exposure && exposure->transition == hdr_stereo::ExposureInfo::TRANSITION_EYES_APART) {
    dropEyesApart(*exposure, *left_info, *right_info);
    return;
  }
  hdr_stereo::StereoCameraModel model;
  cv::Mat left, right;
  try {
    model = fromCameraInfo(*left_info, *right_info);
    left = prepare(*left_msg, *left_info, left_rectifier_);
    right = prepare(*right_msg, *right_info, right_rectifier_);
  } catch (const ImageError& error) {
    drops_.report("image", error.what());
    return;
  } catch (const cv::Exception& error) {
    drops_.report("opencv", error.what());
    return;
  } catch (const std::exception& error) {
    drops_.report("camera_info", error.what());
    return;
  }
  const std_msgs::Header& header = left_info->header;
  hdr_stereo::stereo::MatcherParams params;
  const auto start = std::chrono::steady_clock::now();
  try {
    std::lock_guard<std::mutex> lock(matcher_mutex_);
    matcher_.compute(left, right, result_);
    params = matcher_.params();
  } catch (const std::exception& error) {
    drops_.report("matcher", error.what());
    return;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  diagnostics_->matched(seconds);

  if (!exposure) exposure = exposures_.at(header.stamp);  // arrived while matching
  // The statistics pass and the valid mask cost ~7% of a frame (perf): only
  // for a listener (the camera, sim_run_monitor), not for nobody.
  if (output_.wantsStats()) {
    hdr_stereo::DisparityStats stats = toDisparityStatsMsg(
        hdr_stereo::stereo::computeStatistics(result_, seconds), header, exposure.get());
    drops_.fill(stats);
    // Probe frames carry their valid mask (the camera chooses settings by
    // coverage), and so do frames whose ExposureInfo has not arrived yet.
    if (!exposure || exposure->mode == hdr_stereo::ExposureInfo::MODE_PROBE) {
      attachValidMask(hdr_stereo::stereo::validMaskOf(result_), &stats);
    }
    output_.publishStats(std::move(stats));
  }

  // stereo_image_proc's d = u_l - u_r - (cx_l - cx_r), for verged principal points.
  const double offset = principalPointOffset(*left_info, *right_info);
  output_.publishFrame(result_, left, model, params, header, offset);

  // The cycle merge only while someone listens (its topics are latched: a
  // late subscriber gets the next completed cycle).
  if (!output_.wantsMerge()) return;
  // The merge rule is the core's (CycleMerger by the frame's merge tag).
  hdr_stereo::stereo::MergeTag tag;
  try {
    tag = mergeTagOf(exposure.get());
  } catch (const std::invalid_argument& error) {
    // Matched and published all the same: not a dropped frame.
    ROS_WARN_THROTTLE(5.0, "stereo_node: frame not merged: %s", error.what());
    return;
  }
  if (merger_.add(result_, tag)) {
    output_.publishMerged(merger_.merged(), model, params, header, offset);
    ROS_DEBUG("stereo_node: merged %d frames", merger_.mergedFrames());
  }
}

}  // namespace hdr_stereo_ros
