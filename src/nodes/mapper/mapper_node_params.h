#pragma once

#include <ros/node_handle.h>

#include <string>

#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/mapper_ranges.h"

namespace hdr_stereo_ros {

// ~resolution's range [m] (the core's, mapper_ranges.h); a map loaded from
// ~map_file is held to it too.
constexpr double kMinResolutionM = hdr_stereo::mapping::ranges::kResolution.min;
constexpr double kMaxResolutionM = hdr_stereo::mapping::ranges::kResolution.max;

// ~save_directory's default: $ROS_HOME, else ~/.ros (ROS's own folder).
std::string defaultSaveDirectory();

// mapper_node's private parameters, each validated against its range at start
// (hdr_stereo_ros::ParameterError names the parameter and the range).
// octomap_server's names are aliases: frame_id (world_frame), sensor_model/hit,
// /miss, /min, /max (prob_hit, prob_miss, clamp_min, clamp_max),
// sensor_model/max_range (max_range; <= 0: no limit); resolution,
// occupancy_min_z, occupancy_max_z and publish_free_space are the same names.
struct MapperNodeParams {
  std::string world_frame;  // frame of the map; clouds are transformed into it
  std::string map_file;     // .bt or .ot loaded at start; empty: start empty
  double tf_timeout_s;      // a cloud waits this long for its transform, then is dropped
  int queue_size;           // clouds waiting for their transform
  int integration_queue;    // clouds waiting for the integration thread; more: oldest dropped
  double publish_rate_hz;
  double autosave_period_s;   // save the map to autosave_path this often (wall time); 0: never
  std::string autosave_path;  // .bt or .ot, written atomically
  // save_map and autosave write only here or below (links included); made
  // when missing. real_save_directory: its realpath, resolved at start.
  std::string save_directory;
  std::string real_save_directory;
  double occupancy_min_z;  // projected_map counts voxels with centre z in (min_z, max_z) [m]
  double occupancy_max_z;
  bool publish_free_space;  // free_cells_vis_array filled (octomap_server's switch; off: empty)
  hdr_stereo::mapping::OccupancyParams occupancy;
  hdr_stereo::mapping::IntegrationParams integration;
};

MapperNodeParams readMapperNodeParams(const ros::NodeHandle& pnh);

}  // namespace hdr_stereo_ros
