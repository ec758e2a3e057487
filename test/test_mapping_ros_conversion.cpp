#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hdr_stereo/ros/map_conversion.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace hdr_stereo_ros {
namespace {

TEST(PointCloudConversion, RoundTripsPointsIncludingNaN) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {nan, nan, nan}, {-4.5f, 0.25f, 1e3f}};
  const auto msg = toPointCloud2(points, "cam", ros::Time(12, 5));
  EXPECT_EQ(msg.header.frame_id, "cam");
  EXPECT_EQ(msg.width, 3u);
  const auto back = fromPointCloud2(msg);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[0], points[0]);
  EXPECT_TRUE(std::isnan(back[1].x()));
  EXPECT_EQ(back[2], points[2]);
}

TEST(PointCloudConversion, ReadsDoubleFieldsAndOrganisedRowPadding) {
  sensor_msgs::PointCloud2 msg;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2Fields(3, "x", 1, sensor_msgs::PointField::FLOAT64, "y", 1,
                                sensor_msgs::PointField::FLOAT64, "z", 1,
                                sensor_msgs::PointField::FLOAT64);
  modifier.resize(4);
  msg.height = 2;
  msg.width = 2;
  msg.row_step = 2 * msg.point_step;
  sensor_msgs::PointCloud2Iterator<double> x(msg, "x");
  for (int i = 0; i < 4; ++i, ++x) {
    x[0] = i;
    x[1] = 10 + i;
    x[2] = 20 + i;
  }
  const auto cloud = fromPointCloud2(msg);
  ASSERT_EQ(cloud.size(), 4u);
  EXPECT_EQ(cloud[3], Eigen::Vector3f(3, 13, 23));
}

// The layouts a mapper meets: stereo_image_proc's point_cloud2 (x y z, rgb at
// 16, point_step 32, made here as stereo_image_proc makes it, with the
// Modifier), ours with the confidence field, pcl::PointXYZI's.
TEST(PointCloudConversion, ReadsStereoImageProcAndOtherLayouts) {
  sensor_msgs::PointCloud2 sip;
  sensor_msgs::PointCloud2Modifier modifier(sip);
  modifier.setPointCloud2FieldsByString(2, "xyz", "rgb");
  modifier.resize(6);
  sip.height = 2;
  sip.width = 3;
  sip.row_step = 3 * sip.point_step;
  ASSERT_EQ(sip.point_step, 32u);
  sensor_msgs::PointCloud2Iterator<float> x(sip, "x");
  sensor_msgs::PointCloud2Iterator<uint8_t> r(sip, "r");
  for (int i = 0; i < 6; ++i, ++x, ++r) {
    x[0] = i;
    x[1] = -i;
    x[2] = i == 4 ? std::numeric_limits<float>::quiet_NaN() : 2.0f * i;
    *r = 200;
  }
  auto cloud = fromPointCloud2(sip);
  ASSERT_EQ(cloud.size(), 6u);
  EXPECT_EQ(cloud[5], Eigen::Vector3f(5, -5, 10));
  EXPECT_TRUE(std::isnan(cloud[4].z()));

  sensor_msgs::PointCloud2 xyzi;
  sensor_msgs::PointCloud2Modifier xyzi_modifier(xyzi);
  xyzi_modifier.setPointCloud2Fields(
      4, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
      sensor_msgs::PointField::FLOAT32, "intensity", 1, sensor_msgs::PointField::FLOAT32);
  xyzi_modifier.resize(2);
  sensor_msgs::PointCloud2Iterator<float> p(xyzi, "x");
  p[0] = 1;
  p[1] = 2;
  p[2] = 3;
  p[3] = 99;
  cloud = fromPointCloud2(xyzi);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud[0], Eigen::Vector3f(1, 2, 3));
}

TEST(PointCloudConversion, RejectsMissingFieldsAndShortData) {
  sensor_msgs::PointCloud2 msg;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "rgb");
  modifier.resize(2);
  EXPECT_THROW(fromPointCloud2(msg), std::invalid_argument);
  auto good = toPointCloud2({{1, 2, 3}, {4, 5, 6}}, "f", ros::Time());
  good.data.resize(good.data.size() - 1);
  EXPECT_THROW(fromPointCloud2(good), std::invalid_argument);
}

TEST(MapConversion, MarkersHoldOneCubePerOccupiedLeafColouredByHeight) {
  octomap::OcTree tree(0.25);
  tree.updateNode(octomap::point3d(1.1f, 0.1f, 0.1f), true);
  tree.updateNode(octomap::point3d(1.1f, 0.1f, 2.1f), true);
  tree.updateNode(octomap::point3d(0.6f, 0.1f, 0.1f), false);
  const auto markers = toOccupiedCellsMarkers(tree, "world", ros::Time(3));
  ASSERT_EQ(markers.markers.size(), tree.getTreeDepth() + 1);
  const auto& leaves = markers.markers.back();
  EXPECT_EQ(leaves.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(leaves.header.frame_id, "world");
  EXPECT_DOUBLE_EQ(leaves.scale.x, 0.25);
  ASSERT_EQ(leaves.points.size(), 2u);
  ASSERT_EQ(leaves.colors.size(), 2u);
  EXPECT_NE(leaves.colors[0].r, leaves.colors[1].r);
  EXPECT_EQ(markers.markers.front().action, visualization_msgs::Marker::DELETE);
  const auto centres = toOccupiedCentres(tree, "world", ros::Time(3));
  EXPECT_EQ(centres.width, 2u);
}

// free_cells_vis_array: every free leaf once, green, namespace "free"; the
// occupancy grid message carries the projection as is.
TEST(MapConversion, FreeCellsAndProjectedMap) {
  octomap::OcTree tree(0.25);
  tree.insertRay(octomap::point3d(0, 0, 0), octomap::point3d(3, 0.1, 0.2));
  std::size_t free_leaves = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    free_leaves += !tree.isNodeOccupied(*it);
  ASSERT_GT(free_leaves, 5u);
  const auto markers = toFreeCellsMarkers(tree, "world", ros::Time(5));
  std::size_t points = 0;
  for (const auto& m : markers.markers) {
    EXPECT_EQ(m.ns, "free");
    for (const auto& c : m.colors) {
      EXPECT_EQ(c.g, 1.0f);
      EXPECT_EQ(c.r, 0.0f);
    }
    points += m.points.size();
  }
  EXPECT_EQ(points, free_leaves);

  const auto projected = hdr_stereo::mapping::projectMap(tree, -1.0, 1.0);
  const auto grid = toOccupancyGrid(projected, "world", ros::Time(5));
  EXPECT_EQ(grid.header.frame_id, "world");
  EXPECT_EQ(grid.info.width, static_cast<std::uint32_t>(projected.width));
  EXPECT_EQ(grid.info.height, static_cast<std::uint32_t>(projected.height));
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.25f);
  EXPECT_DOUBLE_EQ(grid.info.origin.position.x, projected.origin_x);
  EXPECT_EQ(grid.data, projected.cells);
  EXPECT_NE(std::find(grid.data.begin(), grid.data.end(), 100), grid.data.end());
  EXPECT_NE(std::find(grid.data.begin(), grid.data.end(), 0), grid.data.end());
}

}  // namespace
}  // namespace hdr_stereo_ros
