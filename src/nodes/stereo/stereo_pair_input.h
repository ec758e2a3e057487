#pragma once

#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "stereo_node_params.h"

namespace hdr_stereo_ros {

// The four inputs of a stereo pair (left|right image and camera_info, as
// stereo_image_proc subscribes them) synchronised into one callback, exact or
// approximate time. Says which input is missing when no pair forms for
// ~sync_check_period, as stereo_image_proc does, and hands pairs the
// synchronizer gave up on to `dropped`.
class StereoPairInput {
 public:
  using PairCallback = std::function<void(
      const sensor_msgs::ImageConstPtr&, const sensor_msgs::CameraInfoConstPtr&,
      const sensor_msgs::ImageConstPtr&, const sensor_msgs::CameraInfoConstPtr&)>;
  // reason, details (as FrameDrops::report), and whether the drop is expected:
  // a single pair lost between pairs that formed (the matcher was busy and a
  // newer frame replaced one eye in its one-message queue), not a run of them.
  using DropCallback = std::function<void(const std::string&, const std::string&, bool)>;

  StereoPairInput(ros::NodeHandle nh, const ros::NodeHandle& pnh, const StereoNodeParams& params,
                  PairCallback pair, DropCallback dropped);

  // Since start (diagnostics): synchronised pairs, and messages of input i
  // (0 left image, 1 left camera_info, 2 right image, 3 right camera_info).
  std::uint64_t pairs() const { return pairs_total_; }
  std::uint64_t received(int input) const { return received_total_[input]; }

 private:
  using Image = sensor_msgs::Image;
  using CameraInfo = sensor_msgs::CameraInfo;
  using ExactPolicy =
      message_filters::sync_policies::ExactTime<Image, CameraInfo, Image, CameraInfo>;
  using ApproximatePolicy =
      message_filters::sync_policies::ApproximateTime<Image, CameraInfo, Image, CameraInfo>;

  void onPair(const sensor_msgs::ImageConstPtr& left,
              const sensor_msgs::CameraInfoConstPtr& left_info,
              const sensor_msgs::ImageConstPtr& right,
              const sensor_msgs::CameraInfoConstPtr& right_info);
  void onUnpaired(const sensor_msgs::ImageConstPtr& left,
                  const sensor_msgs::CameraInfoConstPtr& left_info,
                  const sensor_msgs::ImageConstPtr& right,
                  const sensor_msgs::CameraInfoConstPtr& right_info);
  void countReceived(int input) {
    ++received_[input];
    ++received_total_[input];
  }
  void checkSynchronized();

  PairCallback pair_;
  DropCallback dropped_;
  double sync_check_s_;
  image_transport::ImageTransport it_;
  image_transport::SubscriberFilter left_image_, right_image_;
  message_filters::Subscriber<CameraInfo> left_info_, right_info_;
  std::unique_ptr<message_filters::Synchronizer<ExactPolicy>> exact_;
  std::unique_ptr<message_filters::Synchronizer<ApproximatePolicy>> approximate_;
  std::atomic<int> received_[4] = {{0}, {0}, {0}, {0}};
  std::atomic<int> pairs_received_{0};
  std::atomic<std::uint64_t> received_total_[4] = {{0}, {0}, {0}, {0}};
  std::atomic<std::uint64_t> pairs_total_{0};
  bool paired_since_unpaired_ = true;  // synchronizer callbacks: one thread
  ros::WallTimer sync_check_;
};

}  // namespace hdr_stereo_ros
