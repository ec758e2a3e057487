// Two camera_nodes (dc1394 backend), each on its own fake bus with a pair of
// Format7 cameras at 640x480 mono8 on 400 Mb/s: the 25 Hz pair streams at
// 25 Hz and its diagnostics show the packet size and booking; the 80 Hz pair
// publishes nothing, and its diagnostics say which packet size and bandwidth
// it needed and what fits.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <iostream>
#include <string>

#include "ros_wait.h"

namespace {

std::string value(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key) {
  for (const auto& entry : status.values) {
    if (entry.key == key) return entry.value;
  }
  return "";
}

TEST(CameraNodeDc1394Bandwidth, APairThatFitsStreamsAndOneThatDoesNotSaysWhatFits) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double duration = pnh.param("duration", 6.0);
  int fitting = 0, too_fast = 0;
  double first = 0.0, last = 0.0;
  auto fits = nh.subscribe<sensor_msgs::Image>("/fits/right/image_raw", 200,
                                               [&](const sensor_msgs::Image::ConstPtr& image) {
                                                 if (fitting++ == 0)
                                                   first = image->header.stamp.toSec();
                                                 last = image->header.stamp.toSec();
                                                 EXPECT_EQ(image->width, 640u);
                                               });
  auto fast = nh.subscribe<sensor_msgs::Image>(
      "/too_fast/left/image_raw", 10, [&](const sensor_msgs::Image::ConstPtr&) { ++too_fast; });
  std::string packets, refusal;
  auto diagnostics = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& status : array->status) {
          if (status.name.find("camera") == std::string::npos) continue;
          if (!value(status, "format7 packets").empty()) packets = value(status, "format7 packets");
          if (status.message.find("format7_packet_size auto") != std::string::npos) {
            refusal = status.message;
          }
        }
      });
  hdr_stereo::test::spinFor(duration);
  std::cout << "25 Hz pair: " << fitting << " images; " << packets << "\n80 Hz pair: " << too_fast
            << " images; " << refusal << "\n";
  ASSERT_GT(fitting, 25) << "the 25 Hz pair did not stream";
  EXPECT_NEAR((last - first) / (fitting - 1), 0.04, 0.002) << "not at 25 Hz";
  EXPECT_EQ(packets,
            "968-byte packets (25.1 Hz), 980 bandwidth units per camera, 1960 of 4915 for 2 "
            "cameras");
  EXPECT_EQ(too_fast, 0);
  for (const char* part : {"needs 3104-byte packets", "6232 for the 2 cameras on the bus",
                           "which has 4915", "at most 2440-byte packets fit (up to 62.9 Hz"}) {
    EXPECT_NE(refusal.find(part), std::string::npos) << part << "\n in: " << refusal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_dc1394_bandwidth");
  return RUN_ALL_TESTS();
}
