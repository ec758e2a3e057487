#include "hdr_stereo/sim/visible_surfaces.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace hdr_stereo::sim {

namespace {

bool keyLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// 21 bits per axis: +-1e6 voxels, beyond any scene here.
uint64_t pack(const Eigen::Vector3i& key) {
  constexpr int64_t kOffset = 1 << 20;
  return (static_cast<uint64_t>(key.x() + kOffset) << 42) |
         (static_cast<uint64_t>(key.y() + kOffset) << 21) |
         static_cast<uint64_t>(key.z() + kOffset);
}

Eigen::Vector3i unpack(uint64_t packed) {
  constexpr int64_t kOffset = 1 << 20;
  constexpr uint64_t kMask = (1u << 21) - 1;
  return Eigen::Vector3i(static_cast<int>(static_cast<int64_t>(packed >> 42 & kMask) - kOffset),
                         static_cast<int>(static_cast<int64_t>(packed >> 21 & kMask) - kOffset),
                         static_cast<int>(static_cast<int64_t>(packed & kMask) - kOffset));
}

}  // namespace

Eigen::Vector3i VoxelSet::keyOf(const Eigen::Vector3d& point, double resolution_m) {
  return Eigen::Vector3i(static_cast<int>(std::floor(point.x() / resolution_m)),
                         static_cast<int>(std::floor(point.y() / resolution_m)),
                         static_cast<int>(std::floor(point.z() / resolution_m)));
}

bool VoxelSet::contains(const Eigen::Vector3i& key) const {
  return std::binary_search(keys.begin(), keys.end(), key, keyLess);
}

VoxelSet computeVisibleSurfaceVoxels(SceneRenderer* renderer, const StereoCameraModel& model,
                                     const VisibleSurfaceOptions& options) {
  const Trajectory& trajectory = renderer->scene().trajectory;
  const int step = options.pixel_step > 0
                       ? options.pixel_step
                       : std::max(1, static_cast<int>(options.resolution_m * model.fx /
                                                      (2.0 * options.max_range_m)));
  std::vector<double> times;
  for (double t = 0.0; t < trajectory.duration(); t += options.time_step_s) times.push_back(t);
  times.push_back(trajectory.duration());

  std::unordered_map<uint64_t, float> seen;  // voxel -> range it was first seen at
  cv::Mat1f luminance, depth;
  const double saved_time = renderer->time();
  for (const double t : times) {
    renderer->setTime(t);
    const Eigen::Isometry3d pose = trajectory.worldFromCamera(t);
    renderer->render(pose, model, &luminance, &depth);
    for (int v = step / 2; v < model.height; v += step) {
      const float* z = depth.ptr<float>(v);
      for (int u = step / 2; u < model.width; u += step) {
        if (!(z[u] <= options.max_range_m)) continue;  // also +inf: nothing there
        const Eigen::Vector3d camera_point((u - model.cx) * z[u] / model.fx,
                                           (v - model.cy) * z[u] / model.fy, z[u]);
        seen.emplace(pack(VoxelSet::keyOf(pose * camera_point, options.resolution_m)),
                     static_cast<float>(camera_point.norm()));
      }
    }
  }
  renderer->setTime(saved_time);

  VoxelSet voxels;
  voxels.resolution_m = options.resolution_m;
  std::vector<std::pair<Eigen::Vector3i, float>> sorted;
  sorted.reserve(seen.size());
  for (const auto& [packed, range] : seen) sorted.emplace_back(unpack(packed), range);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return keyLess(a.first, b.first); });
  voxels.keys.reserve(sorted.size());
  voxels.first_range_m.reserve(sorted.size());
  for (const auto& [key, range] : sorted) {
    voxels.keys.push_back(key);
    voxels.first_range_m.push_back(range);
  }
  return voxels;
}

}  // namespace hdr_stereo::sim
