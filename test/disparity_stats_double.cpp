// A test double of stereo_node for camera_node's closed-loop tests: matches
// each rectified pair with the core SAD matcher and publishes its
// DisparityStats (real N), stamped as the pair. Nothing else of stereo_node.
#include <cv_bridge/cv_bridge.h>
#include <hdr_stereo/DisparityStats.h>
#include <message_filters/subscriber.h>
#include <message_filters/time_synchronizer.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <chrono>

#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_statistics.h"

namespace {

class StatsDouble {
 public:
  StatsDouble(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : left_(nh, "left/image_rect", 5),
        right_(nh, "right/image_rect", 5),
        sync_(left_, right_, 10) {
    hdr_stereo::stereo::MatcherParams params;
    params.num_disparities = pnh.param("num_disparities", 64);
    params.window_size = pnh.param("window_size", 15);
    params.threads = 1;
    matcher_.setParams(params);
    pub_ = nh.advertise<hdr_stereo::DisparityStats>("disparity_stats", 10);
    sync_.registerCallback(&StatsDouble::onPair, this);
  }

 private:
  void onPair(const sensor_msgs::ImageConstPtr& left, const sensor_msgs::ImageConstPtr& right) {
    const auto start = std::chrono::steady_clock::now();
    const auto l = cv_bridge::toCvShare(left, "mono8");
    const auto r = cv_bridge::toCvShare(right, "mono8");
    const auto disparity = matcher_.compute(l->image, r->image);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto stats = hdr_stereo::stereo::computeStatistics(disparity, seconds);
    hdr_stereo::DisparityStats message;
    message.header = left->header;
    message.valid_count = stats.valid_count;
    message.total_count = stats.total_count;
    message.valid_fraction = stats.valid_fraction;
    message.mean_confidence = stats.mean_confidence;
    message.mean_valid_confidence = stats.mean_valid_confidence;
    message.processing_time_s = stats.processing_time_s;
    pub_.publish(message);
  }

  message_filters::Subscriber<sensor_msgs::Image> left_;
  message_filters::Subscriber<sensor_msgs::Image> right_;
  message_filters::TimeSynchronizer<sensor_msgs::Image, sensor_msgs::Image> sync_;
  hdr_stereo::stereo::BlockMatcher matcher_;
  ros::Publisher pub_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "disparity_stats_double");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  StatsDouble node(nh, pnh);
  ros::spin();
  return 0;
}
