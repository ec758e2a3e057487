#pragma once

#include <hdr_stereo/DisparityStats.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>

#include <atomic>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo_ros {

// stereo_node's publishers, with stereo_image_proc's topic names and
// conventions: disparity, points2 (and our confidence) per frame, and
// disparity_stats (the camera's limit prober needs it), each built only while
// someone listens; the latched merged_* of the last completed cycle.
// Every message goes out as a shared pointer, so that a subscriber in the same
// nodelet manager gets it without a copy or serialisation.
class StereoOutput {
 public:
  StereoOutput(ros::NodeHandle nh, std::string confidence_encoding, bool cloud_confidence);

  // One matched frame; `offset` is the principal point offset cx_l - cx_r.
  void publishFrame(const hdr_stereo::stereo::DisparityImage& result, const cv::Mat& left_grey,
                    const hdr_stereo::StereoCameraModel& model,
                    const hdr_stereo::stereo::MatcherParams& params, const std_msgs::Header& header,
                    double offset);
  // Whether anyone listens to disparity_stats (the camera does; a drop-in for
  // stereo_image_proc may have no one, and then the statistics are skipped).
  bool wantsStats() const { return stats_pub_.getNumSubscribers() > 0; }
  void publishStats(hdr_stereo::DisparityStats stats);
  // Whether anyone listens to the merged topics (the merge runs only then).
  bool wantsMerge() const;
  void publishMerged(const hdr_stereo::stereo::DisparityImage& merged,
                     const hdr_stereo::StereoCameraModel& model,
                     const hdr_stereo::stereo::MatcherParams& params,
                     const std_msgs::Header& header, double offset);

  // Messages published since start (diagnostics: the output rate).
  std::uint64_t disparitiesPublished() const { return disparities_published_; }

 private:
  std::string confidence_encoding_;
  bool cloud_confidence_;  // points2 carries a confidence field
  ros::Publisher disparity_pub_, confidence_pub_, points_pub_, stats_pub_;
  ros::Publisher merged_pub_, merged_confidence_pub_, merged_stats_pub_;
  std::atomic<std::uint64_t> disparities_published_{0};
};

}  // namespace hdr_stereo_ros
