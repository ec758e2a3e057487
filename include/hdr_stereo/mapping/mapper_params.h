#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <string>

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

// Parameters of the integration of one cloud; may change between clouds.
struct IntegrationParams {
  double min_range = 0.3;              // points nearer to the origin are dropped [m]
  double max_range = 15.0;             // points farther are not hits [m]
  bool clear_beyond_max_range = true;  // points farther clear free space up to max_range
  int hit_threshold = 2;               // bin count a voxel needs to be a hit voxel [points]
  int threads = 1;                     // threads that trace rays (1 or 2 pay off)

  std::string validate() const;
};

}  // namespace hdr_stereo::mapping
