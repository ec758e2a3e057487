#pragma once

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "hdr_stereo/mapping/depth_sensor_model.h"
#include "hdr_stereo/mapping/hit_voxel_binning.h"
#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/voxel_key.h"
#include "hdr_stereo/mapping/voxel_key_set.h"

namespace hdr_stereo::mapping {

// The update one cloud makes to the map: one hit update per hit voxel, one miss
// update per free voxel. The two sets are disjoint (occupied wins over free
// inside a cloud) and each voxel appears once.
struct CloudUpdate {
  std::vector<PackedKey> hit_voxels;
  std::vector<PackedKey> free_voxels;
  // The log-odds of each hit voxel's update (the depth model's); empty: the
  // tree's hit log-odds for all (the constant model's).
  std::vector<float> hit_log_odds;
};

// What became of a cloud's points.
struct IntegrationResult {
  std::size_t points = 0;              // points in the cloud
  std::size_t non_finite_points = 0;   // NaN or infinite coordinates, dropped
  std::size_t near_points = 0;         // nearer than min_range, dropped
  std::size_t far_points = 0;          // beyond max_range, clear free space when configured
  std::size_t outside_map_points = 0;  // outside the octree's coordinate range, dropped
  std::size_t binned_points = 0;       // points binned into voxels
  std::size_t binned_voxels = 0;       // distinct voxels with a bin count of at least 1
  std::size_t hit_voxels = 0;          // voxels whose bin count reached the hit threshold
  std::size_t free_voxels = 0;         // voxels given a miss update
  std::size_t clearing_rays = 0;       // distinct rays cut at max_range (free space only)
  // The sensor model the cloud was integrated with (the constant one for a
  // cloud without uncertainty, whatever the parameters say).
  SensorModel sensor_model = SensorModel::kConstant;
  // The range beyond which points were no hits [m]: the constant model's max
  // range, or the depth model's (the median over the cloud's points of the
  // range where their range sigma reaches half a voxel, capped by max_range).
  double max_range_m = 0.0;
  std::size_t shell_voxels = 0;  // depth model: bins rejected as a neighbour's spill
  double time_s = 0.0;           // wall time of the integration [s]
};

// Integration of one point cloud, seen from a sensor origin, into an OcTree
// (the paper's mapping step): points are range-filtered and binned into voxels;
// every voxel whose bin count reaches the hit threshold is a hit voxel; a ray
// traced from the origin to each hit voxel's centre gives every voxel it
// traverses one miss update, the hit voxel one hit update. Points beyond the
// max range clear free space along their ray up to the max range, without a
// hit, as octomap_server does. With a hit threshold of 1 the update equals
// OctoMap's insertPointCloud(..., discretize=true).
//
// Scratch buffers are kept between clouds; one integrator per thread.
class CloudIntegrator {
 public:
  // Throws std::invalid_argument when `params` are invalid.
  explicit CloudIntegrator(const IntegrationParams& params = IntegrationParams());

  void setParams(const IntegrationParams& params);  // throws like the constructor
  const IntegrationParams& params() const { return params_; }

  // The update `cloud` (in the tree's frame) seen from `origin` makes to `tree`,
  // which is not modified. Throws std::invalid_argument when the origin is not
  // finite or outside the tree.
  // `uncertainty`: one per point of `cloud`, or null (then the constant
  // model); throws std::invalid_argument when its size differs from the cloud's.
  IntegrationResult computeUpdate(const PointCloud& cloud, const Eigen::Vector3f& origin,
                                  const octomap::OcTree& tree, CloudUpdate& update,
                                  const CloudUncertainty* uncertainty = nullptr);

  // computeUpdate() and applyUpdate() into `tree`.
  IntegrationResult integrate(const PointCloud& cloud, const Eigen::Vector3f& origin,
                              octomap::OcTree& tree, const CloudUncertainty* uncertainty = nullptr);

  // The update of the last integrate() call.
  const CloudUpdate& lastUpdate() const { return update_; }

 private:
  // Point counts of binning (a part of IntegrationResult), summed over threads.
  struct BinCounts {
    std::size_t non_finite_points = 0;
    std::size_t near_points = 0;
    std::size_t far_points = 0;
    std::size_t outside_map_points = 0;
    std::size_t binned_points = 0;
    BinCounts& operator+=(const BinCounts& o) {
      non_finite_points += o.non_finite_points;
      near_points += o.near_points;
      far_points += o.far_points;
      outside_map_points += o.outside_map_points;
      binned_points += o.binned_points;
      return *this;
    }
  };
  // One thread's binning: hit voxel candidates, far voxels (counts unused).
  struct Bins {
    HitVoxelBinning hits;
    HitVoxelBinning far;
    BinCounts counts;
  };
  // Below this many points a cloud is binned by one thread.
  static constexpr std::size_t kMinPointsPerThread = 20000;
  static constexpr std::size_t kInitialVoxels = 4096;

  void binPoints(const Eigen::Vector3f* begin, const Eigen::Vector3f* end,
                 const Eigen::Vector3f& origin, const octomap::OcTree& tree, Bins& bins) const;
  void traceRays(const octomap::OcTree& tree, const octomap::point3d& origin, CloudUpdate& update);
  // A sensor model's part of computeUpdate: the hit voxels (and their log-odds)
  // in `update`, the rays' ends in ray_ends_ (hits first) and the counts in
  // `result`; returns the key box of the origin and the ends. The constant model
  // bins on several threads, the depth model (with uncertainty) on one.
  KeyBox computeConstantHits(const PointCloud& cloud, const Eigen::Vector3f& origin,
                             const octomap::OcTreeKey& origin_key, const octomap::OcTree& tree,
                             CloudUpdate& update, IntegrationResult& result);
  KeyBox computeDepthHits(const PointCloud& cloud, const CloudUncertainty& uncertainty,
                          const Eigen::Vector3f& origin, const octomap::OcTree& tree,
                          CloudUpdate& update, IntegrationResult& result);

  IntegrationParams params_;
  std::vector<Bins> bins_;  // one per thread
  std::vector<PackedKey> far_ends_;
  std::vector<octomap::point3d> ray_ends_;
  std::vector<std::vector<PackedKey>> free_per_thread_;
  VoxelKeySet update_set_;
  CloudUpdate update_;
};

}  // namespace hdr_stereo::mapping
