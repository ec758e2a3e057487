#pragma once

// OcTreeKey.h uses size_t, uint16_t and std::vector without including them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <octomap/OcTreeKey.h>

#include <cstdint>
#include <mutex>
#include <unordered_set>
#include <vector>

#include "hdr_stereo/mapping/voxel_key.h"

namespace hdr_stereo::mapping {

// Inclusive box of keys.
struct KeyBox {
  int min[3] = {0, 0, 0};
  int max[3] = {-1, -1, -1};

  bool empty() const { return max[0] < min[0] || max[1] < min[1] || max[2] < min[2]; }
  void extend(const octomap::OcTreeKey& key);
  // Grown by `margin` voxels on every side, within the key range.
  KeyBox padded(int margin) const;
  std::uint64_t volume() const;
};

// The set of voxels of one cloud's update, for deduplication while rays are
// traced: one bit per voxel of the cloud's key box (a cloud is bounded by the
// max range, so the box is small), with insert() telling whether the voxel is
// new. Keys outside the box, or every key when the box is too large for a
// bitmap, go to a hash set instead, so the set is exact for any input.
// insert() may be called from several threads at once.
class VoxelKeySet {
 public:
  // Largest box held as a bitmap [voxels] (32 MB of bits).
  static constexpr std::uint64_t kMaxBitmapVoxels = std::uint64_t{1} << 28;

  // Empties the set and prepares it for keys mostly inside `box`.
  void reset(const KeyBox& box);

  // Adds `key`; true when it was not in the set before. Safe to call
  // concurrently when `concurrent`.
  bool insert(const octomap::OcTreeKey& key, bool concurrent) {
    const int x = key[0] - box_.min[0];
    const int y = key[1] - box_.min[1];
    const int z = key[2] - box_.min[2];
    if (x < 0 || y < 0 || z < 0 || x >= size_[0] || y >= size_[1] || z >= size_[2]) {
      return insertOverflow(key);
    }
    const std::uint64_t index =
        static_cast<std::uint64_t>(x) +
        static_cast<std::uint64_t>(size_[0]) *
            (static_cast<std::uint64_t>(y) + static_cast<std::uint64_t>(size_[1]) * z);
    std::uint64_t& word = bits_[index >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (index & 63);
    if (concurrent) return !(__atomic_fetch_or(&word, bit, __ATOMIC_RELAXED) & bit);
    if (word & bit) return false;
    word |= bit;
    return true;
  }

 private:
  bool insertOverflow(const octomap::OcTreeKey& key);

  KeyBox box_;
  int size_[3] = {0, 0, 0};
  std::vector<std::uint64_t> bits_;
  std::mutex overflow_mutex_;
  std::unordered_set<PackedKey> overflow_;
};

}  // namespace hdr_stereo::mapping
