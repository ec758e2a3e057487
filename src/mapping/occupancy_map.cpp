#include "hdr_stereo/mapping/occupancy_map.h"

#include <stdexcept>

#include "hdr_stereo/mapping/map_file.h"

namespace hdr_stereo::mapping {

namespace {

const OccupancyParams& validated(const OccupancyParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  return params;
}

}  // namespace

OccupancyMap::OccupancyMap(const OccupancyParams& occupancy, const IntegrationParams& integration)
    : occupancy_(validated(occupancy)), integrator_(integration), tree_(makeOcTree(occupancy)) {}

IntegrationResult OccupancyMap::integrate(const PointCloud& cloud, const Eigen::Vector3f& origin,
                                          const CloudUncertainty* uncertainty) {
  const IntegrationResult result = integrator_.integrate(cloud, origin, *tree_, uncertainty);
  counters_.sensor_model_last_cloud = sensorModelName(result.sensor_model);
  counters_.max_range_last_cloud_m = result.max_range_m;
  ++counters_.clouds_integrated;
  counters_.points_integrated += result.binned_points;
  counters_.hit_voxels_last_cloud = result.hit_voxels;
  counters_.insertion_time_s = result.time_s;
  return result;
}

void OccupancyMap::reset() {
  tree_->clear();
  counters_ = MapStatistics();
}

std::size_t OccupancyMap::clearBox(const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  // octomap_server's clearBBXSrv, step for step: a pruned leaf partly in the
  // box is set whole.
  const float free_log_odds = octomap::logodds(tree_->getClampingThresMin());
  std::size_t leaves = 0;
  for (auto it = tree_->begin_leafs_bbx(octomap::point3d(min.x(), min.y(), min.z()),
                                        octomap::point3d(max.x(), max.y(), max.z())),
            end = tree_->end_leafs_bbx();
       it != end; ++it) {
    it->setLogOdds(free_log_odds);
    ++leaves;
  }
  tree_->updateInnerOccupancy();
  return leaves;
}

void OccupancyMap::save(const std::string& path) const {
  saveMap(*tree_, path);
}

void OccupancyMap::load(const std::string& path) {
  std::unique_ptr<octomap::OcTree> loaded = loadMap(path);
  loaded->setProbHit(occupancy_.prob_hit);
  loaded->setProbMiss(occupancy_.prob_miss);
  loaded->setClampingThresMin(occupancy_.clamp_min);
  loaded->setClampingThresMax(occupancy_.clamp_max);
  occupancy_.resolution = loaded->getResolution();
  tree_ = std::move(loaded);
  counters_ = MapStatistics();
}

MapStatistics OccupancyMap::statistics() const {
  MapStatistics stats = treeStatistics(*tree_);
  stats.clouds_integrated = counters_.clouds_integrated;
  stats.points_integrated = counters_.points_integrated;
  stats.hit_voxels_last_cloud = counters_.hit_voxels_last_cloud;
  stats.insertion_time_s = counters_.insertion_time_s;
  stats.sensor_model_last_cloud = counters_.sensor_model_last_cloud;
  stats.max_range_last_cloud_m = counters_.max_range_last_cloud_m;
  return stats;
}

}  // namespace hdr_stereo::mapping
