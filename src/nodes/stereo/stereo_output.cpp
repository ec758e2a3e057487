#include "stereo_output.h"

#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include <boost/make_shared.hpp>

#include "hdr_stereo/ros/point_cloud_conversion.h"
#include "hdr_stereo/ros/stereo_conversion.h"
#include "hdr_stereo/stereo/disparity_noise.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace hdr_stereo_ros {

namespace {

// The message moved (not copied) into the shared pointer roscpp hands to
// subscribers in the same process as it is.
template <typename M>
boost::shared_ptr<M> shared(M&& message) {
  return boost::make_shared<M>(std::move(message));
}

}  // namespace

StereoOutput::StereoOutput(ros::NodeHandle nh, std::string confidence_encoding,
                           bool cloud_confidence)
    : confidence_encoding_(std::move(confidence_encoding)), cloud_confidence_(cloud_confidence) {
  disparity_pub_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", 1);
  confidence_pub_ = nh.advertise<sensor_msgs::Image>("confidence", 1);
  points_pub_ = nh.advertise<sensor_msgs::PointCloud2>("points2", 1);
  stats_pub_ = nh.advertise<hdr_stereo::DisparityStats>("disparity_stats", 10);
  merged_pub_ = nh.advertise<stereo_msgs::DisparityImage>("merged_disparity", 1, true);
  merged_confidence_pub_ = nh.advertise<sensor_msgs::Image>("merged_confidence", 1, true);
  merged_stats_pub_ = nh.advertise<hdr_stereo::DisparityStats>("merged_disparity_stats", 1, true);
}

void StereoOutput::publishStats(hdr_stereo::DisparityStats stats) {
  stats_pub_.publish(shared(std::move(stats)));
}

void StereoOutput::publishFrame(const hdr_stereo::stereo::DisparityImage& result,
                                const cv::Mat& left_grey,
                                const hdr_stereo::StereoCameraModel& model,
                                const hdr_stereo::stereo::MatcherParams& params,
                                const std_msgs::Header& header, double offset) {
  const bool want_disparity = disparity_pub_.getNumSubscribers() > 0;
  const bool want_points = points_pub_.getNumSubscribers() > 0;
  // stereo_image_proc's d = u_l - u_r - (cx_l - cx_r), for verged principal points.
  const cv::Mat disparity =
      want_disparity || want_points ? correctedDisparity(result.disparity, offset) : cv::Mat();
  if (want_disparity) {
    disparity_pub_.publish(shared(toDisparityImageMsg(disparity, model, params, header)));
    ++disparities_published_;
  }
  if (confidence_pub_.getNumSubscribers() > 0) {
    confidence_pub_.publish(
        shared(toConfidenceImage(result.confidence, confidence_encoding_, header)));
  }
  if (want_points) {
    const cv::Mat points = hdr_stereo::stereo::reprojectTo3d(disparity, model);
    // Each point's depth uncertainty, from the rig, the frame's measured
    // disparity noise and its window's texture energy: what the mapper's depth
    // sensor model reads.
    const auto frame = hdr_stereo::stereo::measureFrameDepthUncertainty(
        disparity, result.confidence, model, params.window_size);
    const auto uncertainty = hdr_stereo::stereo::pixelUncertainty(points, result.confidence, frame);
    points_pub_.publish(shared(toStereoPointCloud2(points, left_grey,
                                                   cloud_confidence_ ? &result.confidence : nullptr,
                                                   header, &uncertainty)));
  }
}

bool StereoOutput::wantsMerge() const {
  return merged_pub_.getNumSubscribers() > 0 || merged_confidence_pub_.getNumSubscribers() > 0 ||
         merged_stats_pub_.getNumSubscribers() > 0;
}

void StereoOutput::publishMerged(const hdr_stereo::stereo::DisparityImage& merged,
                                 const hdr_stereo::StereoCameraModel& model,
                                 const hdr_stereo::stereo::MatcherParams& params,
                                 const std_msgs::Header& header, double offset) {
  const cv::Mat disparity = correctedDisparity(merged.disparity, offset);
  merged_pub_.publish(shared(toDisparityImageMsg(disparity, model, params, header)));
  merged_confidence_pub_.publish(
      shared(toConfidenceImage(merged.confidence, confidence_encoding_, header)));
  merged_stats_pub_.publish(
      shared(toDisparityStatsMsg(hdr_stereo::stereo::computeStatistics(merged), header, nullptr)));
}

}  // namespace hdr_stereo_ros
