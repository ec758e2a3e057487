// camera_node (dc1394 backend, fake bus) whose right camera stops sending
// mid-run: the images stop for no longer than max_consecutive_failures capture
// timeouts (and the reopen), then come again; /diagnostics says what happened
// while it happens and after the recovery.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "ros_wait.h"

namespace {

std::string value(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key) {
  for (const auto& entry : status.values) {
    if (entry.key == key) return entry.value;
  }
  return "";
}

TEST(CameraNodeDc1394Stall, RecoversWithinMaxConsecutiveFailuresAndSaysSo) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double duration = pnh.param("duration", 8.0);
  const int failures = pnh.param("max_consecutive_failures", 3);
  const double rate = pnh.param("frame_rate", 30.0);

  std::vector<double> arrivals;
  auto images = nh.subscribe<sensor_msgs::Image>("left/image_raw", 100,
                                                 [&](const sensor_msgs::Image::ConstPtr&) {
                                                   arrivals.push_back(ros::WallTime::now().toSec());
                                                 });
  bool error_seen = false, recovered_seen = false;
  std::string error_text, recovered_text;
  double timeout_s = 0.0;
  auto diagnostics = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& status : array->status) {
          if (status.name.find("camera") == std::string::npos) continue;
          const std::string timeout = value(status, "capture timeout [s]");
          if (!timeout.empty()) timeout_s = std::stod(timeout);
          if (status.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
              status.message.find("no frame within") != std::string::npos) {
            error_seen = true;
            error_text = status.message;
          }
          if (status.level == diagnostic_msgs::DiagnosticStatus::OK &&
              value(status, "reopens") == "1" &&
              value(status, "last reopen cause").find("no frame within") != std::string::npos) {
            recovered_seen = true;
            recovered_text = status.message;
          }
        }
      });

  hdr_stereo::test::spinFor(duration);

  ASSERT_GT(arrivals.size(), 20u) << "camera_node published too few images";
  // The longest pause between two images is the stall and its recovery.
  double longest = 0.0;
  size_t after = 0;
  for (size_t i = 1; i < arrivals.size(); ++i) {
    if (arrivals[i] - arrivals[i - 1] > longest) {
      longest = arrivals[i] - arrivals[i - 1];
      after = i;
    }
  }
  ASSERT_GT(timeout_s, 0.0) << "no capture timeout in the diagnostics";
  const double period = 1.0 / rate;
  // Each failed grab waits at most a period for the left eye and the timeout
  // for the right; then the reopen (two fake config-ROM reads of 50 ms) and a
  // frame. 0.5 s of slack for a loaded machine.
  const double bound = failures * (timeout_s + period) + 0.1 + period + 0.5;
  std::cout << "longest pause between images " << longest << " s (bound " << bound
            << " s, capture timeout " << timeout_s << " s), " << arrivals.size() << " images\n";
  EXPECT_GT(longest, timeout_s) << "no stall seen: the fake camera never stopped";
  EXPECT_LT(longest, bound) << "images stopped for " << longest << " s (bound " << bound << " s)";
  EXPECT_GT(arrivals.size() - after, 20u) << "images did not come back after the stall";
  EXPECT_TRUE(error_seen) << "no ERROR diagnostic naming the timeout";
  EXPECT_TRUE(recovered_seen) << "no OK diagnostic saying the camera was reopened";
  EXPECT_NE(recovered_text.find("recovered after 1 reopen(s)"), std::string::npos)
      << recovered_text;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_dc1394_stall");
  return RUN_ALL_TESTS();
}
