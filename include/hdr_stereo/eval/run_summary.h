#pragma once

// What one run of the pipeline on the simulator achieved, as sim_run_monitor
// writes it (run.yaml) and demo_report reads it to put runs side by side.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "hdr_stereo/common/frame_accounting.h"

namespace hdr_stereo::eval {

struct RunSummary {
  std::string scene;
  std::string mode;                  // exposure mode of the run (auto, bracket, ...)
  std::string limits;                // bracket settings (adaptive, paper, full); empty otherwise
  double scene_time_s = 0.0;         // scene time covered [s]
  double wall_time_s = 0.0;          // wall time from the first frame to the end [s]
  FrameCounts frames;                // published / matched / integrated
  double mean_valid_fraction = 0.0;  // over matched frames [0..1]
  double mean_matching_time_ms = 0.0;
  uint64_t limit_probes = 0;
  double limit_min = 0.0, limit_max = 0.0;  // after the last probe
  double resolution_m = 0.0;
  uint64_t occupied_voxels = 0;  // the paper's voxel fill
  uint64_t free_voxels = 0;
  std::string sensor_model;         // the mapper's (map_stats), "" when unknown
  double mapper_max_range_m = 0.0;  // its max range, mean over the clouds [m]
  bool compared_with_truth = false;
  uint64_t reference_voxels = 0;  // voxels a perfect sensor sees
  double precision = 0.0, recall = 0.0;
  // Occupied voxels farther than the truth's range from the path: not judged.
  uint64_t beyond_truth_voxels = 0;
  std::string map_path;               // saved map, empty if saving failed
  std::string error;                  // why the run is incomplete, empty if it is not
  std::vector<Eigen::Vector3d> path;  // vehicle positions [m]
};

// The run's name in tables and titles: the mode, with the bracket settings
// ("bracket (paper)"), since runs that differ only in `limits` are otherwise
// told apart by nothing.
std::string runLabel(const RunSummary& summary);

// Throws std::runtime_error naming the file when it cannot be written or read.
void writeRunSummary(const RunSummary& summary, const std::string& path);
RunSummary readRunSummary(const std::string& path);

}  // namespace hdr_stereo::eval
