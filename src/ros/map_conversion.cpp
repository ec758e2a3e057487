#include "hdr_stereo/ros/map_conversion.h"

#include <algorithm>
#include <limits>

#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace hdr_stereo_ros {

namespace {

// One CUBE_LIST per tree depth (id = depth, namespace ns); `colour` of a cell
// centre's height, or nullptr for the height colour map over the cells' heights.
visualization_msgs::MarkerArray cellMarkers(
    const octomap::OcTree& tree, const std::vector<hdr_stereo::mapping::OccupiedCell>& cells,
    const std::string& ns, const std_msgs::ColorRGBA* colour, const std::string& frame_id,
    const ros::Time& stamp) {
  double min_z = std::numeric_limits<double>::max();
  double max_z = std::numeric_limits<double>::lowest();
  for (const auto& cell : cells) {
    min_z = std::min(min_z, cell.centre.z());
    max_z = std::max(max_z, cell.centre.z());
  }
  visualization_msgs::MarkerArray array;
  const unsigned depth = tree.getTreeDepth();
  array.markers.resize(depth + 1);
  for (const auto& cell : cells) {
    visualization_msgs::Marker& marker = array.markers[cell.depth];
    geometry_msgs::Point point;
    point.x = cell.centre.x();
    point.y = cell.centre.y();
    point.z = cell.centre.z();
    marker.points.push_back(point);
    if (colour) {
      marker.colors.push_back(*colour);
      continue;
    }
    const Eigen::Vector3f rgb = hdr_stereo::mapping::heightColour(cell.centre.z(), min_z, max_z);
    std_msgs::ColorRGBA height_colour;
    height_colour.r = rgb.x();
    height_colour.g = rgb.y();
    height_colour.b = rgb.z();
    height_colour.a = 1.0f;
    marker.colors.push_back(height_colour);
  }
  for (unsigned i = 0; i <= depth; ++i) {
    visualization_msgs::Marker& marker = array.markers[i];
    marker.header.frame_id = frame_id;
    marker.header.stamp = stamp;
    marker.ns = ns;
    marker.id = static_cast<int>(i);
    marker.type = visualization_msgs::Marker::CUBE_LIST;
    const double size = tree.getNodeSize(i);
    marker.scale.x = marker.scale.y = marker.scale.z = size;
    marker.pose.orientation.w = 1.0;
    if (colour) {
      marker.color = *colour;
    } else {
      marker.color.b = 1.0f;
      marker.color.a = 1.0f;
    }
    marker.action = marker.points.empty() ? visualization_msgs::Marker::DELETE
                                          : visualization_msgs::Marker::ADD;
  }
  return array;
}

}  // namespace

visualization_msgs::MarkerArray toOccupiedCellsMarkers(const octomap::OcTree& tree,
                                                       const std::string& frame_id,
                                                       const ros::Time& stamp) {
  return cellMarkers(tree, hdr_stereo::mapping::occupiedCells(tree), "map", nullptr, frame_id,
                     stamp);
}

visualization_msgs::MarkerArray toFreeCellsMarkers(const octomap::OcTree& tree,
                                                   const std::string& frame_id,
                                                   const ros::Time& stamp) {
  // octomap_server's color_free default: opaque green, namespace "free".
  std_msgs::ColorRGBA green;
  green.g = 1.0f;
  green.a = 1.0f;
  return cellMarkers(tree, hdr_stereo::mapping::freeCells(tree), "free", &green, frame_id, stamp);
}

nav_msgs::OccupancyGrid toOccupancyGrid(const hdr_stereo::mapping::ProjectedMap& map,
                                        const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = frame_id;
  grid.header.stamp = stamp;
  grid.info.map_load_time = stamp;
  grid.info.resolution = static_cast<float>(map.resolution);
  grid.info.width = static_cast<std::uint32_t>(map.width);
  grid.info.height = static_cast<std::uint32_t>(map.height);
  grid.info.origin.position.x = map.origin_x;
  grid.info.origin.position.y = map.origin_y;
  grid.info.origin.orientation.w = 1.0;
  grid.data = map.cells;
  return grid;
}

sensor_msgs::PointCloud2 toOccupiedCentres(const octomap::OcTree& tree, const std::string& frame_id,
                                           const ros::Time& stamp) {
  std::vector<Eigen::Vector3f> centres;
  for (const auto& cell : hdr_stereo::mapping::occupiedCells(tree)) {
    centres.push_back(cell.centre.cast<float>());
  }
  return toPointCloud2(centres, frame_id, stamp);
}

hdr_stereo::MapStats toMapStats(const hdr_stereo::mapping::MapStatistics& stats,
                                const std_msgs::Header& header) {
  hdr_stereo::MapStats msg;
  msg.header = header;
  msg.resolution_m = stats.resolution_m;
  msg.occupied_voxels = stats.occupied_voxels;
  msg.free_voxels = stats.free_voxels;
  msg.memory_bytes = stats.memory_bytes;
  msg.clouds_integrated = stats.clouds_integrated;
  msg.points_integrated = stats.points_integrated;
  msg.hit_voxels_last_cloud = static_cast<std::uint32_t>(stats.hit_voxels_last_cloud);
  msg.insertion_time_s = stats.insertion_time_s;
  msg.sensor_model = stats.sensor_model_last_cloud;
  msg.max_range_m = stats.max_range_last_cloud_m;
  return msg;
}

}  // namespace hdr_stereo_ros
