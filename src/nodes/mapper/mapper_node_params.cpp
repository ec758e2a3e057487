#include "mapper_node_params.h"

#include <hdr_stereo/MapperConfig.h>

#include "hdr_stereo/common/save_directory.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/ros/parameters.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace hdr_stereo_ros {

namespace {

// The parameter to read: ours, or octomap_server's name for the same thing
// when only that one is set (a launch file written for octomap_server works);
// both set is refused, naming both.
std::string aliased(const ros::NodeHandle& pnh, const std::string& ours,
                    const std::string& octomap_server) {
  if (!pnh.hasParam(octomap_server)) return ours;
  if (pnh.hasParam(ours)) {
    throw ParameterError("parameters ~" + ours + " and ~" + octomap_server +
                         " (octomap_server's name for it) are both set: set one");
  }
  return octomap_server;
}

}  // namespace

std::string defaultSaveDirectory() {
  const char* ros_home = std::getenv("ROS_HOME");
  if (ros_home != nullptr && *ros_home != '\0') return ros_home;
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr && *home != '\0' ? home : "/tmp") + "/.ros";
}

MapperNodeParams readMapperNodeParams(const ros::NodeHandle& pnh) {
  MapperNodeParams p;
  p.world_frame = typedParam(pnh, aliased(pnh, "world_frame", "frame_id"), "world");
  if (p.world_frame.empty()) throw ParameterError("parameter ~world_frame must not be empty");
  p.map_file = typedParam(pnh, "map_file", "");
  p.tf_timeout_s = boundedParam(pnh, "tf_timeout", 1.0, 0.0, 60.0, "s");
  p.queue_size = boundedParam(pnh, "queue_size", 10, 1, 1000, "clouds");
  p.integration_queue = boundedParam(pnh, "integration_queue", 5, 1, 1000, "clouds");

  // Fixed for the map's life; defaults are octomap_server's.
  hdr_stereo::mapping::OccupancyParams& o = p.occupancy;
  o.resolution = boundedParam(pnh, "resolution", 0.25, kMinResolutionM, kMaxResolutionM, "m");
  o.prob_hit = boundedParam(pnh, aliased(pnh, "prob_hit", "sensor_model/hit"), 0.7, 0.5, 0.999, "");
  o.prob_miss =
      boundedParam(pnh, aliased(pnh, "prob_miss", "sensor_model/miss"), 0.4, 0.001, 0.5, "");
  o.clamp_min =
      boundedParam(pnh, aliased(pnh, "clamp_min", "sensor_model/min"), 0.12, 0.001, 0.5, "");
  o.clamp_max =
      boundedParam(pnh, aliased(pnh, "clamp_max", "sensor_model/max"), 0.97, 0.5, 0.999, "");

  // The sensor model, fixed for the map's life. Not a dynamic_reconfigure
  // parameter: octomap_server's names put a namespace ~sensor_model/ (hit,
  // miss, min, max, max_range), which a reconfigure server writing ~sensor_model
  // back would erase. A node set up with those names is octomap_server's: the
  // constant model.
  XmlRpc::XmlRpcValue model_value;
  const bool octomap_names = pnh.getParam("sensor_model", model_value) &&
                             model_value.getType() == XmlRpc::XmlRpcValue::TypeStruct;
  if (octomap_names) {
    p.integration.sensor_model = hdr_stereo::mapping::SensorModel::kConstant;
  } else {
    const std::string model = typedParam(pnh, "sensor_model", "depth");
    try {
      p.integration.sensor_model = hdr_stereo::mapping::parseSensorModel(model);
    } catch (const std::invalid_argument&) {
      throw ParameterError("parameter ~sensor_model = '" + model +
                           "' must be depth (the rig's depth uncertainty) or constant "
                           "(octomap_server's)");
    }
  }

  // Runtime parameters: ranges and defaults from cfg/Mapper.cfg, declared there once.
  const auto& def = hdr_stereo::MapperConfig::__getDefault__();
  const auto& min = hdr_stereo::MapperConfig::__getMin__();
  const auto& max = hdr_stereo::MapperConfig::__getMax__();
  hdr_stereo::mapping::IntegrationParams& i = p.integration;
  i.min_range = boundedParam(pnh, "min_range", def.min_range, min.min_range, max.min_range, "m");
  const std::string max_range = aliased(pnh, "max_range", "sensor_model/max_range");
  if (max_range == "max_range") {
    i.max_range = boundedParam(pnh, "max_range", def.max_range, min.max_range, max.max_range, "m");
  } else {
    // octomap_server's: <= 0 (its default -1) means no limit, here the largest allowed.
    const double value = typedParam(pnh, max_range, -1.0);
    i.max_range = value <= 0.0 ? max.max_range
                               : boundedParam(pnh, max_range, def.max_range, min.max_range,
                                              max.max_range, "m (<= 0: no limit)");
  }
  i.clear_beyond_max_range = typedParam(pnh, "clear_beyond_max_range", def.clear_beyond_max_range);
  i.hit_threshold = boundedParam(pnh, "hit_threshold", def.hit_threshold, min.hit_threshold,
                                 max.hit_threshold, "points");
  i.threads = boundedParam(pnh, "threads", 1, 1, 8, "threads");
  p.publish_rate_hz =
      boundedParam(pnh, "publish_rate", def.publish_rate, min.publish_rate, max.publish_rate, "Hz");
  p.autosave_period_s = boundedParam(pnh, "autosave_period", 0.0, 0.0, 86400.0, "s (0: off)");
  p.autosave_path = typedParam(pnh, "autosave_path", "");
  p.save_directory = typedParam(pnh, "save_directory", defaultSaveDirectory());
  try {
    p.real_save_directory = hdr_stereo::prepareSaveDirectory(p.save_directory, "~save_directory");
  } catch (const hdr_stereo::SavePathError& error) {
    throw ParameterError("parameter " + std::string(error.what()));
  }
  if (p.autosave_period_s > 0.0) {
    if (p.autosave_path.empty()) {
      throw ParameterError("parameter ~autosave_period = " + std::to_string(p.autosave_period_s) +
                           " s needs ~autosave_path (a .bt or .ot file)");
    }
    try {
      hdr_stereo::mapping::mapFormatOf(p.autosave_path);
      hdr_stereo::resolveSavePath(p.autosave_path, p.real_save_directory, "~save_directory");
    } catch (const hdr_stereo::mapping::MapFileError& error) {
      throw ParameterError("parameter ~autosave_path: " + std::string(error.what()));
    } catch (const hdr_stereo::SavePathError& error) {
      throw ParameterError("parameter ~autosave_path: " + std::string(error.what()));
    }
  }
  // projected_map's height band, octomap_server's names and defaults (no band).
  p.occupancy_min_z = typedParam(pnh, "occupancy_min_z", -std::numeric_limits<double>::infinity());
  p.occupancy_max_z = typedParam(pnh, "occupancy_max_z", std::numeric_limits<double>::infinity());
  if (std::isnan(p.occupancy_min_z) || std::isnan(p.occupancy_max_z) ||
      !(p.occupancy_max_z > p.occupancy_min_z)) {
    throw ParameterError("parameters ~occupancy_min_z = " + std::to_string(p.occupancy_min_z) +
                         " and ~occupancy_max_z = " + std::to_string(p.occupancy_max_z) +
                         " m: the band needs min_z < max_z");
  }
  p.publish_free_space = typedParam(pnh, "publish_free_space", false);
  if (!(i.constantModelMaxRange() > i.min_range)) {
    throw ParameterError(
        "parameter ~max_range must be greater than ~min_range (0: the sensor "
        "model's own range, 15 m for the constant model)");
  }
  return p;
}

}  // namespace hdr_stereo_ros
