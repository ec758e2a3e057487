// stereo_node: SAD block matching with texture confidence on a stereo pair; a
// drop-in for stereo_image_proc's disparity + point_cloud2 nodelets.
//
// Subscribes  left/image_rect, right/image_rect (left/image_raw, right/image_raw
//             with ~rectify), left/camera_info, right/camera_info, exposure_info
// Publishes   disparity (stereo_msgs/DisparityImage), confidence (sensor_msgs/Image,
//             ~confidence_encoding), points2 (PointCloud2: stereo_image_proc's x y z rgb;
//             + confidence with ~cloud_confidence),
//             disparity_stats (hdr_stereo/DisparityStats, every frame; with the
//             valid mask on probe frames and frames of unknown exposure), merged_disparity,
//             merged_confidence, merged_disparity_stats (latched; the static merge of the last
//             completed exposure set, by the frame's ExposureInfo merge tag).
// Parameters  cfg/Stereo.cfg (dynamic_reconfigure) and, at start only: queue_size,
//             approximate_sync, rectify, confidence_encoding, merge_frames, threads,
//             sync_check_period (warn after this long without a synchronized pair).
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>

#include <boost/bind/bind.hpp>

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>

#include "hdr_stereo/common/drop_log.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/exposure_feedback.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"
#include "hdr_stereo/ros/stereo_config.h"
#include "hdr_stereo/ros/stereo_conversion.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace {

using namespace boost::placeholders;
using sensor_msgs::CameraInfo;
using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

constexpr double kThrottleS = 5.0;
constexpr double kSyncCheckS = 10.0;     // as stereo_image_proc's sync warning
constexpr size_t kExposureMemory = 100;  // ExposureInfos kept for matching stamps

class StereoNode {
 public:
  StereoNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), it_(nh) {
    // Every start parameter is checked before the dynamic_reconfigure server
    // exists: the server would clamp out-of-range values silently and write
    // the clamped value over the user's on the parameter server.
    const int queue_size = hdr_stereo_ros::boundedParam(pnh, "queue_size", 5, 1, 1000, "messages");
    const bool approximate = hdr_stereo_ros::typedParam(pnh, "approximate_sync", false);
    rectify_ = hdr_stereo_ros::typedParam(pnh, "rectify", false);
    cloud_confidence_ = hdr_stereo_ros::typedParam(pnh, "cloud_confidence", false);
    confidence_encoding_ =
        hdr_stereo_ros::choiceParam(pnh, "confidence_encoding", "32FC1", {"32FC1", "16UC1"});
    const int merge_frames =
        hdr_stereo_ros::boundedParam(pnh, "merge_frames", 5, 1, 1000, "frames");
    threads_ = hdr_stereo_ros::boundedParam(pnh, "threads", 0, 0, 64, "(0: OpenCV's count)");
    merger_ = hdr_stereo::stereo::CycleMerger(merge_frames);
    hdr_stereo::StereoConfig config = hdr_stereo_ros::startStereoConfig(pnh);
    sync_check_s_ = hdr_stereo_ros::boundedParam(pnh, "sync_check_period", 10.0, 0.5, 3600.0, "s");
    matcher_.setParams(hdr_stereo_ros::toMatcherParams(config, threads_));
    last_good_config_ = config;

    disparity_pub_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", 1);
    confidence_pub_ = nh.advertise<Image>("confidence", 1);
    points_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points2", 1);
    stats_pub_ = nh.advertise<hdr_stereo::DisparityStats>("disparity_stats", 10);
    merged_pub_ = nh.advertise<stereo_msgs::DisparityImage>("merged_disparity", 1, true);
    merged_confidence_pub_ = nh.advertise<Image>("merged_confidence", 1, true);
    merged_stats_pub_ = nh.advertise<hdr_stereo::DisparityStats>("merged_disparity_stats", 1, true);

    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<hdr_stereo::StereoConfig>>(
        reconfigure_mutex_, pnh);
    {
      std::lock_guard<boost::recursive_mutex> lock(reconfigure_mutex_);
      reconfigure_->updateConfig(config);
    }
    reconfigure_->setCallback([this](hdr_stereo::StereoConfig& c, uint32_t) { reconfigure(c); });

    exposure_sub_ = nh.subscribe("exposure_info", 50, &StereoNode::exposureCallback, this);
    const std::string image = rectify_ ? "image_raw" : "image_rect";
    image_transport::TransportHints hints("raw", ros::TransportHints(), pnh);
    left_image_.subscribe(it_, "left/" + image, 1, hints);
    right_image_.subscribe(it_, "right/" + image, 1, hints);
    left_info_.subscribe(nh, "left/camera_info", 1);
    right_info_.subscribe(nh, "right/camera_info", 1);
    if (approximate) {
      approximate_.reset(new ApproximateSync(ApproximatePolicy(queue_size), left_image_, left_info_,
                                             right_image_, right_info_));
      approximate_->registerCallback(boost::bind(&StereoNode::pairCallback, this, _1, _2, _3, _4));
    } else {
      exact_.reset(new ExactSync(ExactPolicy(queue_size), left_image_, left_info_, right_image_,
                                 right_info_));
      exact_->registerCallback(boost::bind(&StereoNode::pairCallback, this, _1, _2, _3, _4));
      exact_->getPolicy()->registerDropCallback(
          boost::bind(&StereoNode::pairDropped, this, _1, _2, _3, _4));
    }
    diagnostics_.setHardwareID("none");
    diagnostics_.add("frame drops", this, &StereoNode::diagnoseDrops);
    diagnostics_timer_ = nh.createWallTimer(
        ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
    // Like stereo_image_proc: say which input is missing when no pair forms
    // (e.g. no camera_info, or stamps that never match under exact sync).
    left_image_.registerCallback([this](const ImageConstPtr&) { ++received_[0]; });
    left_info_.registerCallback([this](const CameraInfoConstPtr&) { ++received_[1]; });
    right_image_.registerCallback([this](const ImageConstPtr&) { ++received_[2]; });
    right_info_.registerCallback([this](const CameraInfoConstPtr&) { ++received_[3]; });
    sync_check_ = nh.createWallTimer(ros::WallDuration(sync_check_s_),
                                     [this](const ros::WallTimerEvent&) { checkSynchronized(); });
    ROS_INFO(
        "stereo_node: matching %s pairs (%s sync), window %d, disparities %d..%d, %s SAD kernel",
        image.c_str(), approximate ? "approximate" : "exact", config.correlation_window_size,
        config.min_disparity, config.min_disparity + config.disparity_range - 1,
        hdr_stereo::stereo::sadKernelName(matcher_.sadKernel()));
  }

 private:
  using ExactPolicy =
      message_filters::sync_policies::ExactTime<Image, CameraInfo, Image, CameraInfo>;
  using ApproximatePolicy =
      message_filters::sync_policies::ApproximateTime<Image, CameraInfo, Image, CameraInfo>;
  using ExactSync = message_filters::Synchronizer<ExactPolicy>;
  using ApproximateSync = message_filters::Synchronizer<ApproximatePolicy>;

  void reconfigure(hdr_stereo::StereoConfig& config) {
    const std::string changes = hdr_stereo_ros::sanitizeStereoConfig(config);
    if (!changes.empty())
      ROS_WARN("stereo_node: reconfigure adjusted to the nearest accepted values: %s",
               changes.c_str());
    try {
      std::lock_guard<std::mutex> lock(matcher_mutex_);
      matcher_.setParams(hdr_stereo_ros::toMatcherParams(config, threads_));
      last_good_config_ = config;
    } catch (const std::invalid_argument& error) {
      // Reverted, so that the server (and dynparam get) shows what is in use
      // and the next change starts from a good config, not the rejected one.
      ROS_ERROR("stereo_node: reconfigure rejected, previous parameters kept: %s", error.what());
      config = last_good_config_;
    }
  }

  void exposureCallback(const hdr_stereo::ExposureInfoConstPtr& info) {
    std::lock_guard<std::mutex> lock(exposure_mutex_);
    exposures_.push_back(info);
    if (exposures_.size() > kExposureMemory) exposures_.pop_front();
  }

  hdr_stereo::ExposureInfoConstPtr exposureAt(const ros::Time& stamp) {
    std::lock_guard<std::mutex> lock(exposure_mutex_);
    for (auto it = exposures_.rbegin(); it != exposures_.rend(); ++it) {
      if ((*it)->header.stamp == stamp) return *it;
    }
    return nullptr;
  }

  // The rectified grey image of one eye, or throws with what is wrong.
  cv::Mat prepare(const Image& image, const CameraInfo& info,
                  hdr_stereo::stereo::Rectifier& rectifier) {
    if (image.width != info.width || image.height != info.height) {
      throw hdr_stereo_ros::ImageError(
          "image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
          " differs from its camera_info " + std::to_string(info.width) + "x" +
          std::to_string(info.height));
    }
    cv::Mat grey = hdr_stereo_ros::toMono8(image);
    if (!rectify_) return grey;
    rectifier.setCalibration(hdr_stereo_ros::toEyeCalibration(info));
    cv::Mat rectified;
    rectifier.rectify(grey, rectified);
    return rectified;
  }

  void checkSynchronized() {
    const int pairs = pairs_received_.exchange(0);
    int counts[4];
    for (int i = 0; i < 4; ++i) counts[i] = received_[i].exchange(0);
    if (pairs > 0 || (counts[0] == 0 && counts[2] == 0)) return;
    ROS_WARN(
        "stereo_node: no synchronized stereo pair in the last %.0f s, though it received: "
        "left image %d, left camera_info %d, right image %d, right camera_info %d (a missing "
        "camera_info, or stamps that differ under exact sync: try ~approximate_sync)",
        sync_check_s_, counts[0], counts[1], counts[2], counts[3]);
  }

  // Counted per reason (diagnostics, disparity_stats); logged per reason at
  // most once per kThrottleS with the count, so one bad input does not hide another.
  void reportDrop(const std::string& reason, const std::string& what) {
    std::lock_guard<std::mutex> lock(drop_mutex_);
    if (!drops_.count(reason, ros::WallTime::now().toSec())) return;
    ROS_ERROR("stereo_node: frame dropped (%s): %s [%llu dropped for this reason]", reason.c_str(),
              what.c_str(), static_cast<unsigned long long>(drops_.count(reason)));
  }

  // A pair the synchronizer gave up on: one eye (or its camera_info) did not
  // arrive with the same stamp before newer ones filled the queue.
  void pairDropped(const ImageConstPtr& left, const CameraInfoConstPtr& left_info,
                   const ImageConstPtr& right, const CameraInfoConstPtr& right_info) {
    std::string missing;
    if (!left) missing += " left image";
    if (!left_info) missing += " left camera_info";
    if (!right) missing += " right image";
    if (!right_info) missing += " right camera_info";
    const ros::Time stamp = left         ? left->header.stamp
                            : right      ? right->header.stamp
                            : left_info  ? left_info->header.stamp
                            : right_info ? right_info->header.stamp
                                         : ros::Time();
    reportDrop("unpaired", "no pair formed at stamp " + std::to_string(stamp.toSec()) +
                               " (missing:" + missing + "), newer messages came first");
  }

  void diagnoseDrops(diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(drop_mutex_);
    const std::uint64_t total = drops_.total();
    if (total > drops_at_last_diagnosis_) {
      status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                      "%llu frames dropped since the last report",
                      static_cast<unsigned long long>(total - drops_at_last_diagnosis_));
    } else {
      status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                     "no frame dropped since the last report");
    }
    drops_at_last_diagnosis_ = total;
    status.add("frames dropped", total);
    for (const auto& [reason, count] : drops_.counts()) status.add("dropped: " + reason, count);
  }

  void fillDrops(hdr_stereo::DisparityStats& stats) {
    std::lock_guard<std::mutex> lock(drop_mutex_);
    stats.frames_dropped = drops_.total();
    for (const auto& [reason, count] : drops_.counts()) {
      stats.drop_reasons.push_back(reason);
      stats.drop_counts.push_back(count);
    }
  }

  void pairCallback(const ImageConstPtr& left_msg, const CameraInfoConstPtr& left_info,
                    const ImageConstPtr& right_msg, const CameraInfoConstPtr& right_info) {
    ++pairs_received_;
    hdr_stereo::StereoCameraModel model;
    cv::Mat left, right;
    try {
      model = hdr_stereo_ros::fromCameraInfo(*left_info, *right_info);
      left = prepare(*left_msg, *left_info, left_rectifier_);
      right = prepare(*right_msg, *right_info, right_rectifier_);
    } catch (const hdr_stereo_ros::ImageError& error) {
      reportDrop("image", error.what());
      return;
    } catch (const cv::Exception& error) {
      reportDrop("opencv", error.what());
      return;
    } catch (const std::exception& error) {
      reportDrop("camera_info", error.what());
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
      reportDrop("matcher", error.what());
      return;
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const auto exposure = exposureAt(header.stamp);
    hdr_stereo::DisparityStats stats = hdr_stereo_ros::toDisparityStatsMsg(
        hdr_stereo::stereo::computeStatistics(result_, seconds), header, exposure.get());
    fillDrops(stats);
    // Probe frames carry their valid mask (the camera chooses settings by
    // coverage), and so do frames whose ExposureInfo has not arrived yet.
    if (!exposure || exposure->mode == hdr_stereo::ExposureInfo::MODE_PROBE) {
      hdr_stereo_ros::attachValidMask(hdr_stereo::stereo::validMaskOf(result_), &stats);
    }
    stats_pub_.publish(stats);

    // Only what someone listens to is built (disparity_stats always: the
    // camera's limit prober needs it).
    const bool want_disparity = disparity_pub_.getNumSubscribers() > 0;
    const bool want_points = points_pub_.getNumSubscribers() > 0;
    // stereo_image_proc's d = u_l - u_r - (cx_l - cx_r), for verged principal points.
    const double offset = left_info->P[2] - right_info->P[2];
    const cv::Mat disparity = want_disparity || want_points
                                  ? hdr_stereo_ros::correctedDisparity(result_.disparity, offset)
                                  : cv::Mat();
    if (want_disparity) {
      disparity_pub_.publish(hdr_stereo_ros::toDisparityImageMsg(disparity, model, params, header));
    }
    if (confidence_pub_.getNumSubscribers() > 0) {
      confidence_pub_.publish(
          hdr_stereo_ros::toConfidenceImage(result_.confidence, confidence_encoding_, header));
    }
    if (want_points) {
      const cv::Mat points = hdr_stereo::stereo::reprojectTo3d(disparity, model);
      points_pub_.publish(hdr_stereo_ros::toStereoPointCloud2(
          points, left, cloud_confidence_ ? &result_.confidence : nullptr, header));
    }

    // The cycle merge only while someone listens (its topics are latched: a
    // late subscriber gets the next completed cycle).
    if (merged_pub_.getNumSubscribers() == 0 && merged_confidence_pub_.getNumSubscribers() == 0 &&
        merged_stats_pub_.getNumSubscribers() == 0) {
      return;
    }
    // The merge rule is the core's (CycleMerger by the frame's merge tag).
    hdr_stereo::stereo::MergeTag tag;
    try {
      tag = hdr_stereo_ros::mergeTagOf(exposure.get());
    } catch (const std::invalid_argument& error) {
      // Matched and published all the same: not a dropped frame.
      ROS_WARN_THROTTLE(5.0, "stereo_node: frame not merged: %s", error.what());
      return;
    }
    if (merger_.add(result_, tag)) publishMerged(model, params, header, offset);
  }

  void publishMerged(const hdr_stereo::StereoCameraModel& model,
                     const hdr_stereo::stereo::MatcherParams& params,
                     const std_msgs::Header& header, double offset) {
    const auto& merged = merger_.merged();
    const cv::Mat disparity = hdr_stereo_ros::correctedDisparity(merged.disparity, offset);
    merged_pub_.publish(hdr_stereo_ros::toDisparityImageMsg(disparity, model, params, header));
    merged_confidence_pub_.publish(
        hdr_stereo_ros::toConfidenceImage(merged.confidence, confidence_encoding_, header));
    merged_stats_pub_.publish(hdr_stereo_ros::toDisparityStatsMsg(
        hdr_stereo::stereo::computeStatistics(merged), header, nullptr));
    ROS_DEBUG("stereo_node: merged %d frames", merger_.mergedFrames());
  }

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<hdr_stereo::StereoConfig>> reconfigure_;
  hdr_stereo::StereoConfig last_good_config_;
  image_transport::SubscriberFilter left_image_, right_image_;
  message_filters::Subscriber<CameraInfo> left_info_, right_info_;
  std::unique_ptr<ExactSync> exact_;
  std::unique_ptr<ApproximateSync> approximate_;
  ros::Subscriber exposure_sub_;
  ros::Publisher disparity_pub_, confidence_pub_, points_pub_, stats_pub_;
  ros::Publisher merged_pub_, merged_confidence_pub_, merged_stats_pub_;

  bool rectify_ = false;
  std::string confidence_encoding_;
  bool cloud_confidence_ = false;  // points2 carries a confidence field
  int threads_ = 0;
  std::mutex matcher_mutex_;  // reconfigure vs. matching, should spinners be added
  hdr_stereo::stereo::BlockMatcher matcher_;
  hdr_stereo::stereo::DisparityImage result_;
  hdr_stereo::stereo::Rectifier left_rectifier_, right_rectifier_;
  hdr_stereo::stereo::CycleMerger merger_;
  std::mutex exposure_mutex_;
  std::deque<hdr_stereo::ExposureInfoConstPtr> exposures_;
  std::mutex drop_mutex_;
  hdr_stereo::DropLog drops_{kThrottleS};
  std::uint64_t drops_at_last_diagnosis_ = 0;
  diagnostic_updater::Updater diagnostics_;
  ros::WallTimer diagnostics_timer_;
  std::atomic<int> received_[4] = {{0}, {0}, {0}, {0}};
  std::atomic<int> pairs_received_{0};
  ros::WallTimer sync_check_;
  double sync_check_s_ = 10.0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "stereo_node");
  hdr_stereo_ros::keepFrameBuffersMapped();
  // Outlive the try block: destroying the last handle shuts ROS (and its
  // logging) down, and the error below must still be printed.
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    StereoNode node{nh, pnh};
    ros::spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("stereo_node: %s", error.what());
    return 1;
  }
  return 0;
}
