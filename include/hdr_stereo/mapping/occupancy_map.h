#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <string>

#include "hdr_stereo/mapping/cloud_integrator.h"
#include "hdr_stereo/mapping/map_statistics.h"
#include "hdr_stereo/mapping/mapper_params.h"

namespace hdr_stereo::mapping {

// The mapper's state: the log-odds octree, the integrator that writes clouds
// into it, and the counters of what went in. What mapper_node holds.
class OccupancyMap {
 public:
  // Throws std::invalid_argument when either parameter set is invalid.
  OccupancyMap(const OccupancyParams& occupancy, const IntegrationParams& integration);

  // Integrates `cloud` (in the map frame) seen from `origin` [m]; `uncertainty`
  // (one per point, or null) feeds the depth sensor model.
  IntegrationResult integrate(const PointCloud& cloud, const Eigen::Vector3f& origin,
                              const CloudUncertainty* uncertainty = nullptr);

  void setIntegrationParams(const IntegrationParams& params) { integrator_.setParams(params); }
  const IntegrationParams& integrationParams() const { return integrator_.params(); }
  const OccupancyParams& occupancyParams() const { return occupancy_; }

  // Empties the map and the counters.
  void reset();
  // octomap_server's clear_bbx: every leaf in the box [min, max] (bounds
  // included, the map frame, m) set to the clamping minimum (free, as sure as
  // the map can be), inner nodes updated; returns the number of leaves set.
  std::size_t clearBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max);
  // Writes the map (.bt or .ot); throws MapFileError.
  void save(const std::string& path) const;
  // Replaces the map by a file's (whose resolution then wins) and resets the
  // counters; the sensor model stays this map's. Throws MapFileError.
  void load(const std::string& path);

  const octomap::OcTree& tree() const { return *tree_; }
  MapStatistics statistics() const;

 private:
  OccupancyParams occupancy_;
  CloudIntegrator integrator_;
  std::unique_ptr<octomap::OcTree> tree_;
  MapStatistics counters_;  // only the counter fields are used
};

}  // namespace hdr_stereo::mapping
