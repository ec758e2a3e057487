#pragma once

#include <octomap/OcTree.h>

#include "hdr_stereo/mapping/cloud_integrator.h"

namespace hdr_stereo::mapping {

// Writes a cloud's update into the tree with the tree's log-odds model: a miss
// update for each free voxel, a hit update for each hit voxel (update.hit_log_odds'
// value where it has them), then inner nodes
// are brought up to date (occupancy = max of children, equal leaves pruned), so
// the tree is in the state OctoMap's non-lazy updateNode would leave it in.
void applyUpdate(const CloudUpdate& update, octomap::OcTree& tree);

}  // namespace hdr_stereo::mapping
