// camera_node with backend:=dc1394 on a machine without the cameras it is told
// to use (no FireWire bus here): it must stay up, publish no images, say that
// no camera or bus was found naming the GUIDs it looked for, and keep saying so
// (it keeps retrying), on /rosout or /diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>

#include <algorithm>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_options.h"

#include "ros_wait.h"

namespace {

struct Report {
  double time_s;
  std::string text;
};

bool saysNotFound(const std::string& text) {
  return text.find("no IIDC camera found") != std::string::npos ||
         text.find("no FireWire bus") != std::string::npos;
}

TEST(CameraNodeNoDevice, ReportsWhatItLookedForStaysUpAndKeepsRetrying) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const std::string node = pnh.param<std::string>("camera_node", "/camera");
  const double duration = pnh.param("duration", 8.0);
  std::vector<std::string> guids;
  for (const char* name : {"left_guid", "right_guid"}) {
    const auto guid = hdr_stereo::camera::parseDc1394Guid(pnh.param<std::string>(name, ""));
    ASSERT_TRUE(guid) << "~" << name << " must be the GUID camera_node was given";
    guids.push_back(hdr_stereo::camera::formatDc1394Guid(*guid));
  }

  std::vector<Report> reports;
  int images = 0;
  auto rosout = nh.subscribe<rosgraph_msgs::Log>(
      "/rosout", 100, [&](const rosgraph_msgs::Log::ConstPtr& log) {
        if (log->name == node) reports.push_back({ros::WallTime::now().toSec(), log->msg});
      });
  auto diagnostics = nh.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100, [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
        for (const auto& status : array->status) {
          std::string text = status.name + ": " + status.message;
          for (const auto& value : status.values) text += "; " + value.key + ": " + value.value;
          reports.push_back({ros::WallTime::now().toSec(), text});
        }
      });
  auto count = [&](const sensor_msgs::Image::ConstPtr&) { ++images; };
  auto left = nh.subscribe<sensor_msgs::Image>("left/image_raw", 10, count);
  auto right = nh.subscribe<sensor_msgs::Image>("right/image_raw", 10, count);

  hdr_stereo::test::spinFor(duration);

  std::vector<Report> not_found;
  std::copy_if(reports.begin(), reports.end(), std::back_inserter(not_found),
               [](const Report& r) { return saysNotFound(r.text); });
  ASSERT_FALSE(not_found.empty()) << node << " never said that no camera or bus was found ("
                                  << reports.size() << " reports from it)";
  for (const std::string& guid : guids) {
    EXPECT_TRUE(
        std::any_of(not_found.begin(), not_found.end(),
                    [&](const Report& r) { return r.text.find(guid) != std::string::npos; }))
        << "no report names GUID " << guid << "; one said: " << not_found.back().text;
  }
  // Still reporting well after the first failure: it keeps retrying.
  EXPECT_GE(not_found.back().time_s - not_found.front().time_s, duration / 4)
      << "the no-camera error stopped after " << not_found.front().text;
  EXPECT_EQ(images, 0);

  std::vector<std::string> nodes;
  ASSERT_TRUE(ros::master::getNodes(nodes));
  EXPECT_NE(std::find(nodes.begin(), nodes.end(), node), nodes.end())
      << node << " is no longer running";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_dc1394_no_device");
  return RUN_ALL_TESTS();
}
