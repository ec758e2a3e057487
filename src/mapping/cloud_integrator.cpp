#include "hdr_stereo/mapping/cloud_integrator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>

#include "hdr_stereo/mapping/tree_update.h"
#include "hdr_stereo/mapping/voxel_ray.h"

namespace hdr_stereo::mapping {

namespace {

octomap::point3d toPoint3d(const Eigen::Vector3f& p) {
  return octomap::point3d(p.x(), p.y(), p.z());
}

// The inner box of the voxel the last binned point fell into, when every point
// of the voxel passes the range filter.
struct InnerVoxel {
  bool valid = false;
  PackedKey key = 0;
  float lo[3] = {0, 0, 0};
  float hi[3] = {0, 0, 0};

  bool contains(const Eigen::Vector3f& p) const {
    return valid && p.x() >= lo[0] && p.x() <= hi[0] && p.y() >= lo[1] && p.y() <= hi[1] &&
           p.z() >= lo[2] && p.z() <= hi[2];
  }

  void set(const octomap::OcTreeKey& k, const KeyQuantizer& quantizer,
           const Eigen::Vector3f& origin, float min_range_sq, float max_range_sq) {
    double nearest_sq = 0.0;
    double farthest_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      quantizer.innerInterval(k[i], lo[i], hi[i]);
      const double below = static_cast<double>(lo[i]) - origin[i];
      const double above = static_cast<double>(hi[i]) - origin[i];
      const double gap = below > 0 ? below : (above < 0 ? -above : 0.0);
      nearest_sq += gap * gap;
      farthest_sq += std::max(below * below, above * above);
    }
    // The float range test of a point errs by ~1e-7 relative; 1e-4 is safe.
    valid = farthest_sq * (1.0 + 1e-4) < max_range_sq &&
            (min_range_sq == 0.0f || nearest_sq * (1.0 - 1e-4) > min_range_sq);
    key = packKey(k);
  }
};

// Inner boxes of recently entered voxels, direct-mapped by key hash.
struct CachedVoxel {
  PackedKey key = ~PackedKey{0};
  InnerVoxel box;
};
constexpr int kVoxelCacheBits = 10;

}  // namespace

CloudIntegrator::CloudIntegrator(const IntegrationParams& params) {
  setParams(params);
}

void CloudIntegrator::setParams(const IntegrationParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  params_ = params;
}

void CloudIntegrator::binPoints(const Eigen::Vector3f* begin, const Eigen::Vector3f* end,
                                const Eigen::Vector3f& origin, const octomap::OcTree& tree,
                                Bins& bins) const {
  // Tables start small and grow to the voxel count of the clouds seen.
  bins.hits.clear(kInitialVoxels);
  bins.far.clear(kInitialVoxels);
  bins.counts = BinCounts();
  BinCounts& result = bins.counts;
  const float min_range_sq = static_cast<float>(params_.min_range * params_.min_range);
  const double max_range = params_.constantModelMaxRange();
  const float max_range_sq = static_cast<float>(max_range * max_range);
  const KeyQuantizer quantizer(tree);
  octomap::OcTreeKey key;
  // Fast path: runs of neighbouring pixels inside one voxel that lies wholly
  // within the range limits are counted by 6 comparisons a point (NaN fails
  // them), without range test or key computation. Exact: the box is a
  // conservative inner box of the voxel, the range margin far above rounding.
  InnerVoxel run_voxel;
  std::uint32_t run = 0;
  thread_local std::vector<CachedVoxel> voxel_cache;
  voxel_cache.assign(std::size_t{1} << kVoxelCacheBits, CachedVoxel());
  auto flush_run = [&] {
    if (run > 0) bins.hits.add(run_voxel.key, run);
    result.binned_points += run;
    run = 0;
  };
  for (const Eigen::Vector3f* it = begin; it != end; ++it) {
    const Eigen::Vector3f& p = *it;
    if (run_voxel.contains(p)) {
      ++run;
      continue;
    }
    flush_run();
    if (!p.allFinite()) {
      ++result.non_finite_points;
      continue;
    }
    // A voxel wholly inside the range limits (seen before in this cloud: the
    // row above crossed it) needs no range test; its box becomes the run's.
    if (quantizer.key(p.x(), p.y(), p.z(), key)) {
      const PackedKey packed = packKey(key);
      CachedVoxel& cached = voxel_cache[hashKey(packed) >> (64 - kVoxelCacheBits)];
      if (cached.key != packed) {
        cached.key = packed;
        cached.box.set(key, quantizer, origin, min_range_sq, max_range_sq);
      }
      if (cached.box.valid) {
        run_voxel = cached.box;
        bins.hits.add(packed);
        ++result.binned_points;
        continue;
      }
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
        if (quantizer.key(p.x(), p.y(), p.z(), key)) {
          bins.far.add(packKey(key));
        } else {
          ++result.outside_map_points;
        }
      }
      continue;
    }
    if (!quantizer.key(p.x(), p.y(), p.z(), key)) {
      ++result.outside_map_points;
      continue;
    }
    bins.hits.add(packKey(key));
    ++result.binned_points;
  }
  flush_run();
}

IntegrationResult CloudIntegrator::computeUpdate(const PointCloud& cloud,
                                                 const Eigen::Vector3f& origin,
                                                 const octomap::OcTree& tree, CloudUpdate& update,
                                                 const CloudUncertainty* uncertainty) {
  const auto start = std::chrono::steady_clock::now();
  octomap::OcTreeKey origin_key;
  if (!origin.allFinite() || !tree.coordToKeyChecked(toPoint3d(origin), origin_key)) {
    throw std::invalid_argument("sensor origin is not finite or outside the map");
  }
  update.hit_voxels.clear();
  update.free_voxels.clear();
  update.hit_log_odds.clear();
  if (uncertainty != nullptr && uncertainty->size() != cloud.size()) {
    throw std::invalid_argument("the cloud's uncertainty has " +
                                std::to_string(uncertainty->size()) + " entries for " +
                                std::to_string(cloud.size()) + " points");
  }

  IntegrationResult result;
  result.points = cloud.size();
  const KeyBox box = params_.sensor_model == SensorModel::kDepth && uncertainty != nullptr
                         ? computeDepthHits(cloud, *uncertainty, origin, tree, update, result)
                         : computeConstantHits(cloud, origin, origin_key, tree, update, result);
  result.clearing_rays = ray_ends_.size() - update.hit_voxels.size();
  // One voxel of margin: float rounding may step the DDA one voxel past an end.
  update_set_.reset(box.padded(1));
  for (PackedKey hit : update.hit_voxels) update_set_.insert(unpackKey(hit), false);
  traceRays(tree, toPoint3d(origin), update);
  result.hit_voxels = update.hit_voxels.size();
  result.free_voxels = update.free_voxels.size();
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

KeyBox CloudIntegrator::computeConstantHits(const PointCloud& cloud, const Eigen::Vector3f& origin,
                                            const octomap::OcTreeKey& origin_key,
                                            const octomap::OcTree& tree, CloudUpdate& update,
                                            IntegrationResult& result) {
  result.sensor_model = SensorModel::kConstant;
  result.max_range_m = params_.constantModelMaxRange();
  // Binning is split over the threads by cloud rows; the bins are merged.
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(params_.threads, cloud.size() / kMinPointsPerThread));
  if (bins_.size() < threads) bins_.resize(threads);
  auto bin = [&](std::size_t thread) {
    const std::size_t begin = cloud.size() * thread / threads;
    const std::size_t end = cloud.size() * (thread + 1) / threads;
    binPoints(cloud.data() + begin, cloud.data() + end, origin, tree, bins_[thread]);
  };
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(bin, t);
  bin(0);
  for (std::thread& worker : workers) worker.join();
  Bins& bins = bins_[0];
  for (std::size_t t = 1; t < threads; ++t) {
    bins_[t].hits.mergeInto(bins.hits);
    bins_[t].far.mergeInto(bins.far);
    bins.counts += bins_[t].counts;
  }
  result.non_finite_points = bins.counts.non_finite_points;
  result.near_points = bins.counts.near_points;
  result.far_points = bins.counts.far_points;
  result.outside_map_points = bins.counts.outside_map_points;
  result.binned_points = bins.counts.binned_points;
  octomap::OcTreeKey key;
  result.binned_voxels = bins.hits.voxelCount();
  bins.hits.hitVoxels(static_cast<std::uint32_t>(params_.hit_threshold), update.hit_voxels);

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
  bins.far.hitVoxels(1, far_ends_);
  const octomap::point3d origin_point = toPoint3d(origin);
  for (PackedKey far : far_ends_) {
    const octomap::point3d direction =
        (tree.keyToCoord(unpackKey(far)) - origin_point).normalized();
    const octomap::point3d end =
        origin_point + direction * static_cast<float>(params_.constantModelMaxRange());
    if (tree.coordToKeyChecked(end, key)) {
      ray_ends_.push_back(end);
      box.extend(key);
    }
  }
  return box;
}

KeyBox CloudIntegrator::computeDepthHits(const PointCloud& cloud,
                                         const CloudUncertainty& uncertainty,
                                         const Eigen::Vector3f& origin, const octomap::OcTree& tree,
                                         CloudUpdate& update, IntegrationResult& result) {
  result.sensor_model = SensorModel::kDepth;
  const double voxel = tree.getResolution();
  const double sigma_limit = reliableRangeSigma(voxel);
  const double cap =
      params_.max_range > 0.0 ? params_.max_range : std::numeric_limits<double>::infinity();
  const double min_range_sq = params_.min_range * params_.min_range;
  const KeyQuantizer quantizer(tree);
  // Per bin: point count and summed range sigma; per far voxel: the range its
  // clearing ray ends at. Insertion order kept, so the update is deterministic.
  struct Bin {
    std::uint32_t count = 0;
    double sigma_sum = 0.0;
    double span_sum = 0.0;  // summed (voxel / footprint)^2: the pixels the voxel spans
  };
  std::unordered_map<PackedKey, Bin> bins;
  std::unordered_map<PackedKey, float> clear_to;
  std::vector<PackedKey> bin_order;
  std::vector<PackedKey> far_order;
  bins.reserve(kInitialVoxels);
  // Every kRangeSample-th point's reliable range, for the cloud's median.
  constexpr std::size_t kRangeSample = 16;
  std::vector<double> reliable_ranges;
  octomap::OcTreeKey key;
  PackedKey last_key = ~PackedKey{0};
  Bin* last_bin = nullptr;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud[i];
    if (!p.allFinite()) {
      ++result.non_finite_points;
      continue;
    }
    const double range = (p - origin).cast<double>().norm();
    if (range * range < min_range_sq) {
      ++result.near_points;
      continue;
    }
    const double sigma = uncertainty[i].range_sigma_m;
    const double reliable_range = reliableRangeOf(range, sigma, voxel);
    if (i % kRangeSample == 0) reliable_ranges.push_back(reliable_range);
    if (sigma > sigma_limit || range > cap) {
      ++result.far_points;
      if (!params_.clear_beyond_max_range) continue;
      if (!quantizer.key(p.x(), p.y(), p.z(), key)) {
        ++result.outside_map_points;
        continue;
      }
      // Free up to where the point is reliable, never within its sigma.
      const float end = static_cast<float>(std::min({cap, reliable_range, range - sigma}));
      if (!(end > 0.0f)) continue;
      const auto [it, inserted] = clear_to.emplace(packKey(key), end);
      if (inserted) {
        far_order.push_back(it->first);
      } else {
        it->second = std::min(it->second, end);
      }
      continue;
    }
    if (!quantizer.key(p.x(), p.y(), p.z(), key)) {
      ++result.outside_map_points;
      continue;
    }
    const PackedKey packed = packKey(key);
    if (packed != last_key) {
      const auto [it, inserted] = bins.try_emplace(packed);
      if (inserted) bin_order.push_back(packed);
      last_key = packed;
      last_bin = &it->second;
    }
    ++last_bin->count;
    last_bin->sigma_sum += sigma;
    const double footprint = uncertainty[i].footprint_m;
    if (footprint > 0.0) last_bin->span_sum += voxel * voxel / (footprint * footprint);
    ++result.binned_points;
  }
  result.binned_voxels = bins.size();
  if (!reliable_ranges.empty()) {
    auto middle = reliable_ranges.begin() + static_cast<std::ptrdiff_t>(reliable_ranges.size() / 2);
    std::nth_element(reliable_ranges.begin(), middle, reliable_ranges.end());
    result.max_range_m = std::min(cap, *middle);
  } else {
    result.max_range_m = std::isfinite(cap) ? cap : 0.0;
  }

  // Hit voxels: a bin of at least hit_threshold points that holds more than
  // its neighbours along the ray (one voxel nearer, one farther) spill into it
  // (a surface's points beyond a voxel face, spill / in-voxel probability of
  // that surface's own count); its log-odds the tree's hit scaled by the
  // in-voxel probability. Its ray stops one range sigma short of its centre.
  const octomap::point3d origin_point = toPoint3d(origin);
  const float hit_log_odds = tree.getProbHitLog();
  auto count_at = [&](const octomap::point3d& c) -> std::uint32_t {
    octomap::OcTreeKey k;
    if (!tree.coordToKeyChecked(c, k)) return 0;
    const auto it = bins.find(packKey(k));
    return it == bins.end() ? 0 : it->second.count;
  };
  ray_ends_.clear();
  octomap::OcTreeKey origin_key;
  tree.coordToKeyChecked(origin_point, origin_key);
  KeyBox box;
  box.extend(origin_key);
  for (PackedKey packed : bin_order) {
    const Bin& bin = bins.at(packed);
    if (bin.count < static_cast<std::uint32_t>(params_.hit_threshold)) continue;
    const double sigma = bin.sigma_sum / bin.count;
    const octomap::OcTreeKey hit_key = unpackKey(packed);
    const octomap::point3d centre = tree.keyToCoord(hit_key);
    const octomap::point3d direction = (centre - origin_point).normalized();
    const std::uint32_t neighbour =
        std::max(count_at(centre - direction * static_cast<float>(voxel)),
                 count_at(centre + direction * static_cast<float>(voxel)));
    const double in_voxel = inVoxelProbability(sigma, voxel);
    const double spill = spillProbability(sigma, voxel);
    // What a surface seen face-on in the next voxel spills into this one: the
    // pixels the voxel spans at its range times the spill.
    const double face_on_spill = spill * bin.span_sum / bin.count;
    if (bin.count <= face_on_spill || bin.count <= spill / in_voxel * neighbour) {
      ++result.shell_voxels;
      continue;
    }
    update.hit_voxels.push_back(packed);
    update.hit_log_odds.push_back(static_cast<float>(hit_log_odds * in_voxel));
    ray_ends_.push_back(centre - direction * static_cast<float>(sigma));
    box.extend(hit_key);
  }
  for (PackedKey far : far_order) {
    const octomap::point3d direction =
        (tree.keyToCoord(unpackKey(far)) - origin_point).normalized();
    const octomap::point3d end = origin_point + direction * clear_to.at(far);
    if (tree.coordToKeyChecked(end, key)) {
      ray_ends_.push_back(end);
      box.extend(key);
    }
  }
  return box;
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
                                             octomap::OcTree& tree,
                                             const CloudUncertainty* uncertainty) {
  const auto start = std::chrono::steady_clock::now();
  IntegrationResult result = computeUpdate(cloud, origin, tree, update_, uncertainty);
  applyUpdate(update_, tree);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hdr_stereo::mapping
