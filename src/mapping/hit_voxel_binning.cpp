#include "hdr_stereo/mapping/hit_voxel_binning.h"

#include <algorithm>

namespace hdr_stereo::mapping {

namespace {

std::size_t powerOfTwoAtLeast(std::size_t n) {
  std::size_t p = 64;
  while (p < n) p *= 2;
  return p;
}

int log2OfPowerOfTwo(std::size_t p) {
  int bits = 0;
  while ((std::size_t{1} << bits) < p) ++bits;
  return bits;
}

}  // namespace

void HitVoxelBinning::allocate(std::size_t capacity) {
  slots_.assign(capacity, kEmpty);
  counts_.assign(capacity, 0);
  shift_ = 64 - log2OfPowerOfTwo(capacity);
}

void HitVoxelBinning::clear(std::size_t expected_voxels) {
  // Load factor at most 1/2. The table keeps the size it grew to: it follows
  // the voxels a cloud has (thousands), not its points, so that it stays in
  // cache; a table sized for every point would miss the cache on each lookup.
  const std::size_t wanted = powerOfTwoAtLeast(2 * expected_voxels + 2);
  if (wanted > capacity()) {
    allocate(wanted);
  } else {
    for (std::size_t slot : keys_in_order_) slots_[slot] = kEmpty;
  }
  keys_in_order_.clear();
  last_key_ = kEmpty;
}

void HitVoxelBinning::grow() {
  std::vector<PackedKey> keys;
  std::vector<std::uint32_t> counts;
  keys.reserve(keys_in_order_.size());
  for (std::size_t slot : keys_in_order_) {
    keys.push_back(slots_[slot]);
    counts.push_back(counts_[slot]);
  }
  allocate(std::max<std::size_t>(64, 2 * capacity()));
  keys_in_order_.clear();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::size_t slot = findSlot(keys[i]);
    slots_[slot] = keys[i];
    counts_[slot] = counts[i];
    keys_in_order_.push_back(slot);
  }
  last_key_ = kEmpty;
}

std::uint32_t HitVoxelBinning::binCount(PackedKey key) const {
  if (capacity() == 0) return 0;
  const std::size_t slot = findSlot(key);
  return slots_[slot] == key ? counts_[slot] : 0;
}

void HitVoxelBinning::hitVoxels(std::uint32_t hit_threshold,
                                std::vector<PackedKey>& hit_voxels) const {
  for (std::size_t slot : keys_in_order_) {
    if (counts_[slot] >= hit_threshold) hit_voxels.push_back(slots_[slot]);
  }
}

}  // namespace hdr_stereo::mapping
