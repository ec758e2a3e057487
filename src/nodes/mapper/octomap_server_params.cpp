#include "octomap_server_params.h"

#include <cmath>
#include <limits>
#include <utility>

#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

namespace {

// octomap_server's parameters (Noetic's octomap_server.cpp) that the mapper
// does not implement, with what it does instead. Its others are ours or
// aliases (mapper_node_params.h) or implemented here.
const std::vector<std::pair<const char*, const char*>>& notImplemented() {
  static const std::vector<std::pair<const char*, const char*>> names = {
      {"filter_ground", "ground points stay in the map; ~pointcloud_min_z crops by height"},
      {"ground_filter/distance", "no ground filter (~pointcloud_min_z crops by height)"},
      {"ground_filter/angle", "no ground filter (~pointcloud_min_z crops by height)"},
      {"ground_filter/plane_distance", "no ground filter (~pointcloud_min_z crops by height)"},
      {"base_frame_id", "used by octomap_server's ground filter only; the box is in ~world_frame"},
      {"height_map", "the markers are always coloured by height"},
      {"colored_map", "no colour octree: the markers are coloured by height"},
      {"color_factor", "the markers' height colours are octomap_server's default"},
      {"color/r", "the markers are coloured by height"},
      {"color/g", "the markers are coloured by height"},
      {"color/b", "the markers are coloured by height"},
      {"color/a", "the markers are coloured by height"},
      {"color_free/r", "free cells are green"},
      {"color_free/g", "free cells are green"},
      {"color_free/b", "free cells are green"},
      {"color_free/a", "free cells are green"},
      {"filter_speckles", "~hit_threshold drops voxels with too few points instead"},
      {"compress_map", "the tree is pruned when saved (.bt)"},
      {"incremental_2D_projection", "projected_map is computed over the whole tree"},
      {"min_x_size", "projected_map covers the tree's x-y extent"},
      {"min_y_size", "projected_map covers the tree's x-y extent"},
  };
  return names;
}

}  // namespace

OctomapServerParams readOctomapServerParams(const ros::NodeHandle& pnh) {
  OctomapServerParams p;
  const double inf = std::numeric_limits<double>::infinity();
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) {
    const std::string lo = std::string("pointcloud_min_") + axes[a];
    const std::string hi = std::string("pointcloud_max_") + axes[a];
    const double min = typedParam(pnh, lo, -inf), max = typedParam(pnh, hi, inf);
    if (std::isnan(min) || std::isnan(max) || !(min <= max)) {
      throw ParameterError("parameters ~" + lo + " = " + std::to_string(min) + " and ~" + hi +
                           " = " + std::to_string(max) + " m: the box needs min <= max");
    }
    p.pointcloud_box.min[a] = static_cast<float>(min);
    p.pointcloud_box.max[a] = static_cast<float>(max);
  }
  p.latch = typedParam(pnh, "latch", true);
  for (const auto& [name, instead] : notImplemented()) {
    if (pnh.hasParam(name)) {
      p.ignored.push_back("~" + std::string(name) +
                          " (octomap_server's) is not implemented: " + instead);
    }
  }
  return p;
}

}  // namespace hdr_stereo_ros
