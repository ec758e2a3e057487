#include "stereo_pair_input.h"

#include <boost/bind/bind.hpp>

#include <algorithm>
#include <vector>

#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

using namespace boost::placeholders;
using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::ImageConstPtr;

StereoPairInput::StereoPairInput(ros::NodeHandle nh, const ros::NodeHandle& pnh,
                                 const StereoNodeParams& params, PairCallback pair,
                                 DropCallback dropped)
    : pair_(std::move(pair)),
      dropped_(std::move(dropped)),
      sync_check_s_(params.sync_check_period_s),
      it_(nh) {
  const std::string image = params.imageTopic();
  // ~image_transport selects the transport, as for stereo_image_proc. One
  // that is not installed made the subscriber throw (the node aborted, the
  // nodelet failed to load with no reason): refused naming those found.
  const std::string transport = typedParam(pnh, "image_transport", std::string("raw"));
  const std::vector<std::string> loadable = it_.getLoadableTransports();
  if (std::find(loadable.begin(), loadable.end(), "image_transport/" + transport) ==
      loadable.end()) {
    std::string found;
    for (const std::string& name : loadable) {
      found += " " + (name.rfind("image_transport/", 0) == 0 ? name.substr(16) : name);
    }
    throw ParameterError("parameter ~image_transport = '" + transport +
                         "' is not an installed image transport; installed:" +
                         (found.empty() ? std::string(" none") : found));
  }
  image_transport::TransportHints hints("raw", ros::TransportHints(), pnh);
  try {
    left_image_.subscribe(it_, "left/" + image, params.input_queue_size, hints);
    right_image_.subscribe(it_, "right/" + image, params.input_queue_size, hints);
  } catch (const image_transport::TransportLoadException& error) {
    throw ParameterError("parameter ~image_transport = '" + transport +
                         "': cannot be loaded: " + error.what());
  }
  left_info_.subscribe(nh, "left/camera_info", params.input_queue_size);
  right_info_.subscribe(nh, "right/camera_info", params.input_queue_size);
  if (params.approximate_sync) {
    approximate_ = std::make_unique<message_filters::Synchronizer<ApproximatePolicy>>(
        ApproximatePolicy(params.queue_size), left_image_, left_info_, right_image_, right_info_);
    approximate_->registerCallback(boost::bind(&StereoPairInput::onPair, this, _1, _2, _3, _4));
  } else {
    exact_ = std::make_unique<message_filters::Synchronizer<ExactPolicy>>(
        ExactPolicy(params.queue_size), left_image_, left_info_, right_image_, right_info_);
    exact_->registerCallback(boost::bind(&StereoPairInput::onPair, this, _1, _2, _3, _4));
    exact_->getPolicy()->registerDropCallback(
        boost::bind(&StereoPairInput::onUnpaired, this, _1, _2, _3, _4));
  }
  left_image_.registerCallback([this](const ImageConstPtr&) { countReceived(0); });
  left_info_.registerCallback([this](const CameraInfoConstPtr&) { countReceived(1); });
  right_image_.registerCallback([this](const ImageConstPtr&) { countReceived(2); });
  right_info_.registerCallback([this](const CameraInfoConstPtr&) { countReceived(3); });
  sync_check_ = nh.createWallTimer(ros::WallDuration(sync_check_s_),
                                   [this](const ros::WallTimerEvent&) { checkSynchronized(); });
}

void StereoPairInput::onPair(const ImageConstPtr& left, const CameraInfoConstPtr& left_info,
                             const ImageConstPtr& right, const CameraInfoConstPtr& right_info) {
  ++pairs_received_;
  ++pairs_total_;
  paired_since_unpaired_ = true;
  pair_(left, left_info, right, right_info);
}

// A pair the synchronizer gave up on: one eye (or its camera_info) did not
// arrive with the same stamp before newer ones filled the queue.
void StereoPairInput::onUnpaired(const ImageConstPtr& left, const CameraInfoConstPtr& left_info,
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
  dropped_("unpaired",
           "no pair formed at stamp " + std::to_string(stamp.toSec()) + " (missing:" + missing +
               "), newer messages came first",
           paired_since_unpaired_);
  paired_since_unpaired_ = false;
}

void StereoPairInput::checkSynchronized() {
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

}  // namespace hdr_stereo_ros
