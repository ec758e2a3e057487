#include "hdr_stereo/mapping/voxel_key_set.h"

#include <algorithm>

namespace hdr_stereo::mapping {

namespace {
constexpr int kMaxKey = 65535;
}

void KeyBox::extend(const octomap::OcTreeKey& key) {
  if (empty()) {
    for (int i = 0; i < 3; ++i) min[i] = max[i] = key[i];
    return;
  }
  for (int i = 0; i < 3; ++i) {
    min[i] = std::min<int>(min[i], key[i]);
    max[i] = std::max<int>(max[i], key[i]);
  }
}

KeyBox KeyBox::padded(int margin) const {
  if (empty()) return *this;
  KeyBox box;
  for (int i = 0; i < 3; ++i) {
    box.min[i] = std::max(0, min[i] - margin);
    box.max[i] = std::min(kMaxKey, max[i] + margin);
  }
  return box;
}

std::uint64_t KeyBox::volume() const {
  if (empty()) return 0;
  std::uint64_t v = 1;
  for (int i = 0; i < 3; ++i) v *= static_cast<std::uint64_t>(max[i] - min[i] + 1);
  return v;
}

void VoxelKeySet::reset(const KeyBox& box) {
  overflow_.clear();
  if (box.empty() || box.volume() > kMaxBitmapVoxels) {
    box_ = KeyBox();
    size_[0] = size_[1] = size_[2] = 0;
    bits_.clear();
    return;
  }
  box_ = box;
  for (int i = 0; i < 3; ++i) size_[i] = box.max[i] - box.min[i] + 1;
  bits_.assign((box.volume() + 63) / 64, 0);
}

bool VoxelKeySet::insertOverflow(const octomap::OcTreeKey& key) {
  std::lock_guard<std::mutex> lock(overflow_mutex_);
  return overflow_.insert(packKey(key)).second;
}

}  // namespace hdr_stereo::mapping
