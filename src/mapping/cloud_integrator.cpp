#include "hdr_stereo/mapping/cloud_integrator.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "hdr_stereo/mapping/tree_update.h"
#include "hdr_stereo/mapping/voxel_ray.h"

namespace hdr_stereo::mapping {

namespace {

octomap::point3d toPoint3d(const Eigen::Vector3f& p) {
  return octomap::point3d(p.x(), p.y(), p.z());
}

}  // namespace

CloudIntegrator::CloudIntegrator(const IntegrationParams& params) {
  setParams(params);
}

void CloudIntegrator::setParams(const IntegrationParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  params_ = params;
}

IntegrationResult CloudIntegrator::computeUpdate(const PointCloud& cloud,
                                                 const Eigen::Vector3f& origin,
                                                 const octomap::OcTree& tree, CloudUpdate& update) {
  const auto start = std::chrono::steady_clock::now();
  octomap::OcTreeKey origin_key;
  if (!origin.allFinite() || !tree.coordToKeyChecked(toPoint3d(origin), origin_key)) {
    throw std::invalid_argument("sensor origin is not finite or outside the map");
  }
  update.hit_voxels.clear();
  update.free_voxels.clear();

  IntegrationResult result;
  result.points = cloud.size();
  binning_.clear(cloud.size());
  far_voxels_.clear(params_.clear_beyond_max_range ? cloud.size() : 0);
  const float min_range_sq = static_cast<float>(params_.min_range * params_.min_range);
  const float max_range_sq = static_cast<float>(params_.max_range * params_.max_range);
  octomap::OcTreeKey key;
  for (const Eigen::Vector3f& p : cloud) {
    if (!p.allFinite()) {
      ++result.non_finite_points;
      continue;
    }
    const Eigen::Vector3f ray = p - origin;
    const float range_sq = ray.squaredNorm();
    if (range_sq < min_range_sq) {
      ++result.near_points;
      continue;
    }
    if (range_sq > max_range_sq) {
      ++result.far_points;
      // Far points are binned too (one clearing ray per voxel, as OctoMap's
      // discretize); points beyond the tree's range cannot be keyed: dropped.
      if (params_.clear_beyond_max_range) {
        if (tree.coordToKeyChecked(toPoint3d(p), key)) {
          far_voxels_.add(packKey(key));
        } else {
          ++result.outside_map_points;
        }
      }
      continue;
    }
    if (!tree.coordToKeyChecked(toPoint3d(p), key)) {
      ++result.outside_map_points;
      continue;
    }
    binning_.add(packKey(key));
    ++result.binned_points;
  }
  result.binned_voxels = binning_.voxelCount();
  binning_.hitVoxels(static_cast<std::uint32_t>(params_.hit_threshold), update.hit_voxels);

  // Rays end at hit voxels' centres, and clearing rays at max range on the way
  // to far voxels' centres; the set is seeded with the hit voxels so that
  // occupied wins over free.
  ray_ends_.clear();
  KeyBox box;
  box.extend(origin_key);
  for (PackedKey hit : update.hit_voxels) {
    const octomap::OcTreeKey hit_key = unpackKey(hit);
    ray_ends_.push_back(tree.keyToCoord(hit_key));
    box.extend(hit_key);
  }
  far_ends_.clear();
  far_voxels_.hitVoxels(1, far_ends_);
  const octomap::point3d origin_point = toPoint3d(origin);
  for (PackedKey far : far_ends_) {
    const octomap::point3d direction =
        (tree.keyToCoord(unpackKey(far)) - origin_point).normalized();
    const octomap::point3d end = origin_point + direction * static_cast<float>(params_.max_range);
    if (tree.coordToKeyChecked(end, key)) {
      ray_ends_.push_back(end);
      box.extend(key);
    }
  }
  result.clearing_rays = ray_ends_.size() - update.hit_voxels.size();
  // One voxel of margin: float rounding may step the DDA one voxel past an end.
  update_set_.reset(box.padded(1));
  for (PackedKey hit : update.hit_voxels) update_set_.insert(unpackKey(hit), false);
  traceRays(tree, origin_point, update);

  result.hit_voxels = update.hit_voxels.size();
  result.free_voxels = update.free_voxels.size();
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void CloudIntegrator::traceRays(const octomap::OcTree& tree, const octomap::point3d& origin,
                                CloudUpdate& update) {
  const std::size_t threads =
      std::max<std::size_t>(1, std::min<std::size_t>(params_.threads, ray_ends_.size() / 64));
  free_per_thread_.resize(threads);
  const bool concurrent = threads > 1;
  auto trace = [&](std::size_t thread) {
    std::vector<PackedKey>& free_voxels = free_per_thread_[thread];
    free_voxels.clear();
    // Interleaved, so that near and far rays are shared evenly.
    for (std::size_t i = thread; i < ray_ends_.size(); i += threads) {
      traceVoxelRay(tree, origin, ray_ends_[i], [&](const octomap::OcTreeKey& key) {
        if (update_set_.insert(key, concurrent)) free_voxels.push_back(packKey(key));
      });
    }
  };
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(trace, t);
  trace(0);
  for (std::thread& worker : workers) worker.join();
  for (const auto& free_voxels : free_per_thread_) {
    update.free_voxels.insert(update.free_voxels.end(), free_voxels.begin(), free_voxels.end());
  }
}

IntegrationResult CloudIntegrator::integrate(const PointCloud& cloud, const Eigen::Vector3f& origin,
                                             octomap::OcTree& tree) {
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result = computeUpdate(cloud, origin, tree, update_);
  applyUpdate(update_, tree);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hdr_stereo::mapping
