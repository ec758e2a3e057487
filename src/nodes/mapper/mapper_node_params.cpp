#include "mapper_node_params.h"

#include <hdr_stereo/MapperConfig.h>

#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

MapperNodeParams readMapperNodeParams(const ros::NodeHandle& pnh) {
  MapperNodeParams p;
  p.world_frame = typedParam(pnh, "world_frame", "world");
  if (p.world_frame.empty()) throw ParameterError("parameter ~world_frame must not be empty");
  p.map_file = typedParam(pnh, "map_file", "");
  p.tf_timeout_s = boundedParam(pnh, "tf_timeout", 1.0, 0.0, 60.0, "s");
  p.queue_size = boundedParam(pnh, "queue_size", 10, 1, 1000, "clouds");
  p.integration_queue = boundedParam(pnh, "integration_queue", 5, 1, 1000, "clouds");

  // Fixed for the map's life; defaults are octomap_server's.
  hdr_stereo::mapping::OccupancyParams& o = p.occupancy;
  o.resolution = boundedParam(pnh, "resolution", 0.25, 0.01, 10.0, "m");
  o.prob_hit = boundedParam(pnh, "prob_hit", 0.7, 0.5, 0.999, "");
  o.prob_miss = boundedParam(pnh, "prob_miss", 0.4, 0.001, 0.5, "");
  o.clamp_min = boundedParam(pnh, "clamp_min", 0.12, 0.001, 0.5, "");
  o.clamp_max = boundedParam(pnh, "clamp_max", 0.97, 0.5, 0.999, "");

  // Runtime parameters: ranges and defaults from cfg/Mapper.cfg, declared there once.
  const auto& def = hdr_stereo::MapperConfig::__getDefault__();
  const auto& min = hdr_stereo::MapperConfig::__getMin__();
  const auto& max = hdr_stereo::MapperConfig::__getMax__();
  hdr_stereo::mapping::IntegrationParams& i = p.integration;
  i.min_range = boundedParam(pnh, "min_range", def.min_range, min.min_range, max.min_range, "m");
  i.max_range = boundedParam(pnh, "max_range", def.max_range, min.max_range, max.max_range, "m");
  i.clear_beyond_max_range = typedParam(pnh, "clear_beyond_max_range", def.clear_beyond_max_range);
  i.hit_threshold = boundedParam(pnh, "hit_threshold", def.hit_threshold, min.hit_threshold,
                                 max.hit_threshold, "points");
  i.threads = boundedParam(pnh, "threads", 1, 1, 8, "threads");
  p.publish_rate_hz =
      boundedParam(pnh, "publish_rate", def.publish_rate, min.publish_rate, max.publish_rate, "Hz");
  p.autosave_period_s = boundedParam(pnh, "autosave_period", 0.0, 0.0, 86400.0, "s (0: off)");
  p.autosave_path = typedParam(pnh, "autosave_path", "");
  if (p.autosave_period_s > 0.0) {
    if (p.autosave_path.empty()) {
      throw ParameterError("parameter ~autosave_period = " + std::to_string(p.autosave_period_s) +
                           " s needs ~autosave_path (a .bt or .ot file)");
    }
    try {
      hdr_stereo::mapping::mapFormatOf(p.autosave_path);
    } catch (const hdr_stereo::mapping::MapFileError& error) {
      throw ParameterError("parameter ~autosave_path: " + std::string(error.what()));
    }
  }
  if (!(i.max_range > i.min_range)) {
    throw ParameterError("parameter ~max_range must be greater than ~min_range");
  }
  return p;
}

}  // namespace hdr_stereo_ros
