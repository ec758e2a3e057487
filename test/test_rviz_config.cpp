// The shipped rviz config with real rviz (test/rviz_config.test): rviz
// subscribes to every topic the config displays, stays alive while the
// simulated pipeline feeds it, and renders the 3D view on its Xvfb display.
#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>

#include "ros_wait.h"

namespace {

const std::string kRviz = "/stereo/rviz";
// The topics config/hdr_stereo.rviz displays (relative there), in the
// namespace of test/rviz_config.test.
const std::set<std::string> kDisplayedTopics = {"/stereo/occupied_cells_vis_array",
                                                "/stereo/points2", "/stereo/left/image_raw"};

// The topics the master lists node `node` as subscribed to.
std::set<std::string> subscriptionsOf(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::set<std::string> topics;
  if (!ros::master::execute("getSystemState", args, result, payload, true)) return topics;
  XmlRpc::XmlRpcValue& subscribers = payload[1];
  for (int i = 0; i < subscribers.size(); ++i) {
    XmlRpc::XmlRpcValue& nodes = subscribers[i][1];
    for (int j = 0; j < nodes.size(); ++j) {
      if (static_cast<std::string>(nodes[j]) == node) {
        topics.insert(static_cast<std::string>(subscribers[i][0]));
      }
    }
  }
  return topics;
}

// True when node `node`'s own XML-RPC server answers getPid: the process is
// alive and its ROS spinner runs (the master keeps crashed nodes registered).
bool nodeAnswers(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false)) return false;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  const bool ok = client.execute("getPid", pid_args, pid_result) && !client.isFault() &&
                  pid_result.getType() == XmlRpc::XmlRpcValue::TypeArray &&
                  static_cast<int>(pid_result[0]) == 1;
  client.close();
  return ok;
}

TEST(RvizConfig, RvizSubscribesStaysAliveAndRenders) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  int points = 0, markers = 0, images = 0;
  ros::Subscriber points_sub = nh.subscribe<sensor_msgs::PointCloud2>(
      "points2", 5, [&](const sensor_msgs::PointCloud2ConstPtr&) { ++points; });
  ros::Subscriber markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "occupied_cells_vis_array", 5, [&](const visualization_msgs::MarkerArrayConstPtr& m) {
        if (!m->markers.empty()) ++markers;
      });
  ros::Subscriber images_sub = nh.subscribe<sensor_msgs::Image>(
      "left/image_raw", 5, [&](const sensor_msgs::ImageConstPtr&) { ++images; });

  // rviz subscribes to all displayed topics once it has loaded the config.
  const ros::WallTime subscribe_deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  std::set<std::string> subscribed;
  while (ros::ok() && ros::WallTime::now() < subscribe_deadline) {
    subscribed = subscriptionsOf(kRviz);
    bool all = true;
    for (const std::string& topic : kDisplayedTopics) all = all && subscribed.count(topic) > 0;
    if (all) break;
    ros::WallDuration(0.2).sleep();
  }
  for (const std::string& topic : kDisplayedTopics) {
    EXPECT_EQ(subscribed.count(topic), 1u) << kRviz << " is not subscribed to " << topic;
  }

  // The pipeline produces everything rviz shows (wall time: the clock is the camera's).
  hdr_stereo::test::spinUntil([&] { return points > 0 && markers > 0 && images > 0; }, 30.0, 0.05);
  ASSERT_GT(images, 0) << "no left/image_raw from the pipeline";
  ASSERT_GT(points, 0) << "no /points2 from the pipeline";
  ASSERT_GT(markers, 0) << "no occupied voxels on /occupied_cells_vis_array";

  // rviz keeps answering for 5 s of data (roslaunch also ends the test if rviz exits).
  const int points_before = points;
  for (int second = 0; second < 5; ++second) {
    hdr_stereo::test::spinFor(1.0, 0.05);
    ASSERT_TRUE(nodeAnswers(kRviz)) << kRviz << " stopped answering after " << second << " s";
  }
  EXPECT_GT(points, points_before) << "the pipeline stopped while rviz ran";

  // The 3D view is drawn: a screenshot of the Xvfb screen shows the config's
  // background colour (48, 48, 48) over a large area, and the occupied voxels
  // on it in saturated height colours. Colours count right of the panels
  // (the left 30 % of the window, with coloured icons); the grid is grey and
  // the tf axes cover a few hundred pixels, so an empty view counts ~0.
  std::string display;
  ASSERT_TRUE(ros::param::get("/rviz_under_xvfb/display", display));
  const std::string screenshot = pnh.param<std::string>("screenshot", "/tmp/rviz_config.png");
  const std::string command =
      "import -display " + display + " -window root '" + screenshot + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const cv::Mat image = cv::imread(screenshot, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << screenshot;
  const int view_left = image.cols * 3 / 10;
  int background = 0, saturated = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      if (p == cv::Vec3b(48, 48, 48)) ++background;
      if (x < view_left) continue;
      const int spread = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]});
      if (spread > 80) ++saturated;
    }
  }
  const double pixels = static_cast<double>(image.total());
  EXPECT_GT(background / pixels, 0.2) << "no 3D view in " << screenshot;
  const double view_pixels = static_cast<double>(image.rows) * (image.cols - view_left);
  EXPECT_GT(saturated / view_pixels, 0.005) << "no occupied voxels drawn in " << screenshot;
  std::printf("screenshot %s: %dx%d, background %.3f, voxel colours %.4f\n", screenshot.c_str(),
              image.cols, image.rows, background / pixels, saturated / view_pixels);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_rviz_config");
  ros::NodeHandle nh;  // starts the node before the test talks to the master
  return RUN_ALL_TESTS();
}
