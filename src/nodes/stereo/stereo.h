#pragma once

#include <dynamic_reconfigure/server.h>
#include <hdr_stereo/ExposureInfo.h>
#include <hdr_stereo/StereoConfig.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <boost/thread/recursive_mutex.hpp>

#include <memory>
#include <mutex>

#include "exposure_memory.h"
#include "frame_drops.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/rectification.h"
#include "stereo_diagnostics.h"
#include "stereo_node_params.h"
#include "stereo_output.h"
#include "stereo_pair_input.h"

namespace hdr_stereo_ros {

// stereo_node's (and the hdr_stereo/stereo nodelet's) ROS side, a drop-in for
// stereo_image_proc's disparity + point_cloud2 nodelets: a synchronised pair
// (StereoPairInput) is matched by the core's BlockMatcher, published
// (StereoOutput), and, while someone listens, merged per exposure cycle by the
// core's CycleMerger under the frame's ExposureInfo merge tag.
//
// Subscribes  left/image_rect, right/image_rect (left/image_raw, right/image_raw
//             with ~rectify), left/camera_info, right/camera_info, exposure_info
// Publishes   disparity, confidence, points2, disparity_stats, merged_disparity,
//             merged_confidence, merged_disparity_stats (see StereoOutput), /diagnostics
// Parameters  cfg/Stereo.cfg (dynamic_reconfigure) and StereoNodeParams (start only).
// Callbacks come from one queue (the node's spinner, or the nodelet manager's
// single-threaded queue); the matcher is locked against reconfigure all the same.
class Stereo {
 public:
  // Throws ParameterError on a bad parameter.
  Stereo(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void reconfigure(hdr_stereo::StereoConfig& config);
  // The rectified grey image of one eye, or throws with what is wrong.
  cv::Mat prepare(const sensor_msgs::Image& image, const sensor_msgs::CameraInfo& info,
                  hdr_stereo::stereo::Rectifier& rectifier) const;
  void match(const sensor_msgs::ImageConstPtr& left_msg,
             const sensor_msgs::CameraInfoConstPtr& left_info,
             const sensor_msgs::ImageConstPtr& right_msg,
             const sensor_msgs::CameraInfoConstPtr& right_info);
  // A pair the camera tagged with its eyes exposed apart: counted as dropped,
  // its place in its exposure set lost (the set may complete without it).
  void dropEyesApart(const hdr_stereo::ExposureInfo& exposure,
                     const sensor_msgs::CameraInfo& left_info,
                     const sensor_msgs::CameraInfo& right_info);

  StereoNodeParams params_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<hdr_stereo::StereoConfig>> reconfigure_;
  hdr_stereo::StereoConfig last_good_config_;
  std::mutex matcher_mutex_;  // reconfigure vs. matching
  hdr_stereo::stereo::BlockMatcher matcher_;
  hdr_stereo::stereo::DisparityImage result_;
  hdr_stereo::stereo::Rectifier left_rectifier_, right_rectifier_;
  hdr_stereo::stereo::CycleMerger merger_;
  ExposureMemory exposures_;
  FrameDrops drops_;
  StereoOutput output_;
  ros::Subscriber exposure_sub_;
  std::unique_ptr<StereoPairInput> input_;
  std::unique_ptr<StereoDiagnostics> diagnostics_;
};

}  // namespace hdr_stereo_ros
