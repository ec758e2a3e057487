#pragma once

// Core stereo types <-> ROS messages, with stereo_image_proc's conventions, so
// that stereo_node is a drop-in for its disparity and point_cloud2 nodelets.

#include <hdr_stereo/DisparityStats.h>
#include <hdr_stereo/ExposureInfo.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <stereo_msgs/DisparityImage.h>

#include <opencv2/core.hpp>
#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/rectification.h"

namespace hdr_stereo_ros {

// Thrown for images the node cannot use (encoding, size); the message says why.
class ImageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// mono8 as is (shared, no copy), rgb8/bgr8 converted to grey; throws ImageError
// naming the encoding otherwise, or when step/data do not fit the size.
cv::Mat toMono8(const sensor_msgs::Image& image);

// The calibration of one raw eye (K, D, R, P); throws std::invalid_argument if
// the arrays have the wrong length.
hdr_stereo::stereo::EyeCalibration toEyeCalibration(const sensor_msgs::CameraInfo& info);

// stereo_msgs/DisparityImage as stereo_image_proc fills it: 32FC1 disparities
// d = u_l - u_r - (cx_l - cx_r) [pixels], invalid pixels = min_disparity - 1
// (anything below min_disparity is invalid), f = fx of the right eye [pixels],
// T = baseline [m], valid_window = matchedWindow (where our matcher can give a
// valid disparity, border search included), min/max_disparity = searched range, delta_d = 1/16 with
// subpixel refinement (else 1). disparity: the core's, NaN invalid, already
// offset-corrected (see correctedDisparity).
stereo_msgs::DisparityImage toDisparityImageMsg(const cv::Mat& disparity,
                                                const hdr_stereo::StereoCameraModel& model,
                                                const hdr_stereo::stereo::MatcherParams& params,
                                                const std_msgs::Header& header);

// The pixels of a size image where the matcher with params can find a valid
// disparity: the rows whose window fits, the columns from the first one the
// search covers (its left border columns with border_search, where StereoBM
// and stereo_image_proc give up) to the last whose window fits in the right
// image. Every valid pixel lies inside; DisparityImage.valid_window.
cv::Rect matchedWindow(const hdr_stereo::stereo::MatcherParams& params, cv::Size size);

// The matcher's disparity (u_l - u_r) minus the principal point offset
// cx_l - cx_r, as stereo_image_proc publishes it; NaN stays NaN.
cv::Mat correctedDisparity(const cv::Mat& disparity, double principal_point_offset);

// Confidence as sensor_msgs/Image: "32FC1" (texture energy, confidence units) or
// "16UC1" (the same, rounded; it never exceeds 21^2 x 63 < 2^16).
sensor_msgs::Image toConfidenceImage(const cv::Mat& confidence, const std::string& encoding,
                                     const std_msgs::Header& header);

// exposure: nullptr when no ExposureInfo of this frame's stamp was seen.
hdr_stereo::DisparityStats toDisparityStatsMsg(const hdr_stereo::stereo::DisparityStatistics& stats,
                                               const std_msgs::Header& header,
                                               const hdr_stereo::ExposureInfo* exposure);

}  // namespace hdr_stereo_ros
