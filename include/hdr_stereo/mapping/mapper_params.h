#pragma once

#include <octomap/OcTree.h>

#include <array>
#include <memory>
#include <string>

#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/mapping/mapper_ranges.h"

namespace hdr_stereo::mapping {

// Parameters fixed for a map's life: voxel size and the log-odds sensor model.
// Defaults are octomap_server's; 25 cm voxels are the paper's vehicle runs.
struct OccupancyParams {
  double resolution = 0.25;  // voxel edge length [m]
  double prob_hit = 0.7;     // occupancy probability of a hit update
  double prob_miss = 0.4;    // occupancy probability of a miss (free) update
  double clamp_min = 0.12;   // occupancy probabilities are clamped to [clamp_min, clamp_max]
  double clamp_max = 0.97;

  // Empty when usable, else what is wrong, naming the field and its allowed range.
  std::string validate() const;
};

// An empty OcTree configured with `params` (which must be valid).
std::unique_ptr<octomap::OcTree> makeOcTree(const OccupancyParams& params);

// How a cloud's points become evidence (include/hdr_stereo/mapping/depth_sensor_model.h).
enum class SensorModel {
  // From each point's range uncertainty (clouds that carry it; others get the
  // constant model): points whose range sigma exceeds half a voxel are no hits,
  // a hit's log-odds is scaled by the probability that its points lie in it, a
  // bin needs more points than its neighbour along the ray spills into it, and
  // no miss is claimed within a range sigma before a hit.
  kDepth,
  // octomap_server's: every hit and miss alike, out to a fixed range.
  kConstant,
};
inline constexpr std::array kSensorModelNames{
    common::EnumName<SensorModel>{SensorModel::kDepth, "depth"},
    common::EnumName<SensorModel>{SensorModel::kConstant, "constant"},
};
// "depth" / "constant"; parseSensorModel throws std::invalid_argument naming
// the value and the names.
const char* sensorModelName(SensorModel model);
SensorModel parseSensorModel(const std::string& name);

// Parameters of the integration of one cloud; may change between clouds.
struct IntegrationParams {
  SensorModel sensor_model = SensorModel::kDepth;
  double min_range = 0.3;  // points nearer to the origin are dropped [m]
  // Points farther are not hits [m]. 0: the depth model's own range for each
  // point (where its range sigma reaches half a voxel), kConstantModelMaxRange
  // for the constant model; > 0: a cap for both.
  double max_range = 0.0;
  bool clear_beyond_max_range = true;  // points farther clear free space up to max_range
  int hit_threshold = 2;               // bin count a voxel needs to be a hit voxel [points]
  int threads = 1;                     // threads that trace rays (1 or 2 pay off)

  std::string validate() const;
  // The constant model's range: max_range, or kConstantModelMaxRange when it is 0 [m].
  double constantModelMaxRange() const {
    return max_range > 0.0 ? max_range : kConstantModelMaxRange;
  }
};

}  // namespace hdr_stereo::mapping
