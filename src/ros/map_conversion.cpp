#include "hdr_stereo/ros/map_conversion.h"

#include <algorithm>
#include <limits>

#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace hdr_stereo_ros {

visualization_msgs::MarkerArray toOccupiedCellsMarkers(const octomap::OcTree& tree,
                                                       const std::string& frame_id,
                                                       const ros::Time& stamp) {
  const auto cells = hdr_stereo::mapping::occupiedCells(tree);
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
    const Eigen::Vector3f rgb = hdr_stereo::mapping::heightColour(cell.centre.z(), min_z, max_z);
    std_msgs::ColorRGBA colour;
    colour.r = rgb.x();
    colour.g = rgb.y();
    colour.b = rgb.z();
    colour.a = 1.0f;
    marker.colors.push_back(colour);
  }
  for (unsigned i = 0; i <= depth; ++i) {
    visualization_msgs::Marker& marker = array.markers[i];
    marker.header.frame_id = frame_id;
    marker.header.stamp = stamp;
    marker.ns = "map";
    marker.id = static_cast<int>(i);
    marker.type = visualization_msgs::Marker::CUBE_LIST;
    const double size = tree.getNodeSize(i);
    marker.scale.x = marker.scale.y = marker.scale.z = size;
    marker.pose.orientation.w = 1.0;
    marker.color.b = 1.0f;
    marker.color.a = 1.0f;
    marker.action = marker.points.empty() ? visualization_msgs::Marker::DELETE
                                          : visualization_msgs::Marker::ADD;
  }
  return array;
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
  return msg;
}

}  // namespace hdr_stereo_ros
