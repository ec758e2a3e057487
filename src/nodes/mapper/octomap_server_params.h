#pragma once

// octomap_server's parameters beyond the aliases of mapper_node_params.h: the
// ones implemented here (the pass-through box, latch) and a warning by name
// for each other octomap_server parameter set on the node, which the mapper
// does not implement and ignores (doc/vehicle.md has the table).

#include <ros/node_handle.h>

#include <string>
#include <vector>

#include "hdr_stereo/mapping/point_cloud.h"

namespace hdr_stereo_ros {

struct OctomapServerParams {
  // ~pointcloud_min_x .. ~pointcloud_max_z [m, world frame]: points outside
  // are dropped before integration (unbounded by default, as octomap_server).
  hdr_stereo::mapping::PointBox pointcloud_box;
  // ~latch (true, octomap_server's default): map topics latched and built at
  // every change; false: built only for the topics that have subscribers.
  bool latch = true;
  // The octomap_server parameters set on the node and not implemented, each
  // with what the mapper does instead (warned about at start).
  std::vector<std::string> ignored;
};

// Throws ParameterError for a bad box (NaN, min > max, a string).
OctomapServerParams readOctomapServerParams(const ros::NodeHandle& pnh);

}  // namespace hdr_stereo_ros
