#include "hdr_stereo/eval/run_summary.h"

#include "hdr_stereo/common/atomic_file.h"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

namespace hdr_stereo::eval {

std::string runLabel(const RunSummary& s) {
  return s.limits.empty() ? s.mode : s.mode + " (" + s.limits + ")";
}

void writeRunSummary(const RunSummary& s, const std::string& path) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "scene" << YAML::Value << s.scene;
  out << YAML::Key << "mode" << YAML::Value << s.mode;
  out << YAML::Key << "limits" << YAML::Value << s.limits;
  out << YAML::Key << "scene_time_s" << YAML::Value << s.scene_time_s;
  out << YAML::Key << "wall_time_s" << YAML::Value << s.wall_time_s;
  out << YAML::Key << "frames_published" << YAML::Value << s.frames.published;
  out << YAML::Key << "frames_matched" << YAML::Value << s.frames.matched;
  out << YAML::Key << "frames_integrated" << YAML::Value << s.frames.integrated;
  out << YAML::Key << "mean_valid_fraction" << YAML::Value << s.mean_valid_fraction;
  out << YAML::Key << "mean_matching_time_ms" << YAML::Value << s.mean_matching_time_ms;
  out << YAML::Key << "limit_probes" << YAML::Value << s.limit_probes;
  out << YAML::Key << "limit_min" << YAML::Value << s.limit_min;
  out << YAML::Key << "limit_max" << YAML::Value << s.limit_max;
  out << YAML::Key << "resolution_m" << YAML::Value << s.resolution_m;
  out << YAML::Key << "occupied_voxels" << YAML::Value << s.occupied_voxels;
  out << YAML::Key << "free_voxels" << YAML::Value << s.free_voxels;
  out << YAML::Key << "sensor_model" << YAML::Value << s.sensor_model;
  out << YAML::Key << "mapper_max_range_m" << YAML::Value << s.mapper_max_range_m;
  out << YAML::Key << "compared_with_truth" << YAML::Value << s.compared_with_truth;
  out << YAML::Key << "reference_voxels" << YAML::Value << s.reference_voxels;
  out << YAML::Key << "precision" << YAML::Value << s.precision;
  out << YAML::Key << "recall" << YAML::Value << s.recall;
  out << YAML::Key << "beyond_truth_voxels" << YAML::Value << s.beyond_truth_voxels;
  out << YAML::Key << "map_path" << YAML::Value << s.map_path;
  out << YAML::Key << "error" << YAML::Value << s.error;
  out << YAML::Key << "path" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : s.path) {
    out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << p.z() << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;
  // Written whole or not at all: a reader polling for the file never sees half.
  writeFileAtomically(path, std::string(out.c_str()) + "\n");
}

RunSummary readRunSummary(const std::string& path) {
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("cannot read run summary " + path + ": " + e.what());
  }
  try {
    RunSummary s;
    s.scene = node["scene"].as<std::string>();
    s.mode = node["mode"].as<std::string>();
    if (node["limits"]) s.limits = node["limits"].as<std::string>();  // absent before it was kept
    s.scene_time_s = node["scene_time_s"].as<double>();
    s.wall_time_s = node["wall_time_s"].as<double>();
    s.frames.published = node["frames_published"].as<uint64_t>();
    s.frames.matched = node["frames_matched"].as<uint64_t>();
    s.frames.integrated = node["frames_integrated"].as<uint64_t>();
    s.mean_valid_fraction = node["mean_valid_fraction"].as<double>();
    s.mean_matching_time_ms = node["mean_matching_time_ms"].as<double>();
    s.limit_probes = node["limit_probes"].as<uint64_t>();
    s.limit_min = node["limit_min"].as<double>();
    s.limit_max = node["limit_max"].as<double>();
    s.resolution_m = node["resolution_m"].as<double>();
    s.occupied_voxels = node["occupied_voxels"].as<uint64_t>();
    s.free_voxels = node["free_voxels"].as<uint64_t>();
    // Absent before the mapper reported them.
    if (node["sensor_model"]) s.sensor_model = node["sensor_model"].as<std::string>();
    if (node["mapper_max_range_m"]) s.mapper_max_range_m = node["mapper_max_range_m"].as<double>();
    s.compared_with_truth = node["compared_with_truth"].as<bool>();
    s.reference_voxels = node["reference_voxels"].as<uint64_t>();
    s.precision = node["precision"].as<double>();
    s.recall = node["recall"].as<double>();
    if (node["beyond_truth_voxels"])
      s.beyond_truth_voxels = node["beyond_truth_voxels"].as<uint64_t>();
    s.map_path = node["map_path"].as<std::string>();
    s.error = node["error"].as<std::string>();
    for (const auto& p : node["path"]) {
      s.path.emplace_back(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
    }
    return s;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("run summary " + path + ": " + e.what());
  }
}

}  // namespace hdr_stereo::eval
