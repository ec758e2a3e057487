#pragma once

#include <cstdint>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"

namespace hdr_stereo::mapping {

// Binning of a cloud's points into voxels: the bin count of a voxel is the
// number of the cloud's points that fall into it, and a voxel whose bin count
// reaches the hit threshold is a hit voxel (the paper's filter against isolated
// false matches). An open-addressing hash table of packed keys, reused from
// cloud to cloud, so that binning allocates nothing once it has grown.
class HitVoxelBinning {
 public:
  // Forgets all bins; `expected_voxels` sizes the table (no rehash below it).
  void clear(std::size_t expected_voxels);

  // Adds `points` points to the bin of `key`.
  void add(PackedKey key, std::uint32_t points = 1) {
    // Neighbouring pixels mostly fall into the same voxel: skip the lookup.
    if (key == last_key_) {
      counts_[last_slot_] += points;
      return;
    }
    if (2 * (keys_in_order_.size() + 1) > capacity()) grow();
    const std::size_t slot = findSlot(key);
    if (slots_[slot] != kEmpty) {
      counts_[slot] += points;
    } else {
      slots_[slot] = key;
      counts_[slot] = points;
      keys_in_order_.push_back(slot);
    }
    last_key_ = key;
    last_slot_ = slot;
  }

  // Adds every bin of this binning to `target`.
  void mergeInto(HitVoxelBinning& target) const {
    for (std::size_t slot : keys_in_order_) target.add(slots_[slot], counts_[slot]);
  }

  // Number of distinct voxels binned.
  std::size_t voxelCount() const { return keys_in_order_.size(); }
  // Bin count of `key` (0 when no point fell into it).
  std::uint32_t binCount(PackedKey key) const;
  // Appends the voxels whose bin count is at least `hit_threshold` to `hit_voxels`,
  // in the order they were first binned (deterministic).
  void hitVoxels(std::uint32_t hit_threshold, std::vector<PackedKey>& hit_voxels) const;

 private:
  static constexpr PackedKey kEmpty = ~PackedKey{0};

  std::size_t capacity() const { return slots_.size(); }
  std::size_t findSlot(PackedKey key) const {
    const std::size_t mask = capacity() - 1;
    std::size_t slot = hashKey(key) >> shift_;
    while (slots_[slot] != kEmpty && slots_[slot] != key) slot = (slot + 1) & mask;
    return slot;
  }
  void grow();
  void allocate(std::size_t capacity);

  std::vector<PackedKey> slots_;
  std::vector<std::uint32_t> counts_;
  std::vector<std::size_t> keys_in_order_;  // occupied slots, for clearing and iteration
  int shift_ = 64;
  PackedKey last_key_ = kEmpty;
  std::size_t last_slot_ = 0;
};

}  // namespace hdr_stereo::mapping
