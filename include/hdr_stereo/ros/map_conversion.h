#pragma once

// The occupancy map as ROS messages: octomap_server's occupied_cells_vis_array
// (one CUBE_LIST per leaf size, coloured by height), the occupied centres as
// PointCloud2, and MapStats.

#include <hdr_stereo/MapStats.h>
#include <nav_msgs/OccupancyGrid.h>
#include <octomap/OcTree.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "hdr_stereo/mapping/map_statistics.h"
#include "hdr_stereo/mapping/projected_map.h"

namespace hdr_stereo_ros {

// Marker i (id i, namespace "map") holds the occupied leaves of tree depth i as
// cubes of that depth's size; empty depths are DELETE markers, so that cubes
// of a depth that emptied disappear in RViz.
visualization_msgs::MarkerArray toOccupiedCellsMarkers(const octomap::OcTree& tree,
                                                       const std::string& frame_id,
                                                       const ros::Time& stamp);

// The free leaves, the same way (namespace "free", octomap_server's green):
// free_cells_vis_array.
visualization_msgs::MarkerArray toFreeCellsMarkers(const octomap::OcTree& tree,
                                                   const std::string& frame_id,
                                                   const ros::Time& stamp);

// projected_map: the grid in frame_id, origin at cell (0, 0)'s corner, no rotation.
nav_msgs::OccupancyGrid toOccupancyGrid(const hdr_stereo::mapping::ProjectedMap& map,
                                        const std::string& frame_id, const ros::Time& stamp);

// Centres of the occupied leaves (octomap_point_cloud_centers).
sensor_msgs::PointCloud2 toOccupiedCentres(const octomap::OcTree& tree, const std::string& frame_id,
                                           const ros::Time& stamp);

hdr_stereo::MapStats toMapStats(const hdr_stereo::mapping::MapStatistics& stats,
                                const std_msgs::Header& header);

}  // namespace hdr_stereo_ros
