#pragma once

// OcTreeKey.h uses size_t, uint16_t and std::vector without including them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <octomap/OcTree.h>
#include <octomap/OcTreeKey.h>

#include <cstdint>

namespace hdr_stereo::mapping {

// An OcTreeKey packed into one integer (x in bits 0-15, y 16-31, z 32-47), so
// that key sets and bin counts are flat arrays of integers instead of node-based
// containers.
using PackedKey = std::uint64_t;

inline PackedKey packKey(const octomap::OcTreeKey& key) {
  return PackedKey{key[0]} | (PackedKey{key[1]} << 16) | (PackedKey{key[2]} << 32);
}

inline octomap::OcTreeKey unpackKey(PackedKey packed) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(packed & 0xffff),
                            static_cast<octomap::key_type>((packed >> 16) & 0xffff),
                            static_cast<octomap::key_type>((packed >> 32) & 0xffff));
}

// Hash of a packed key for open addressing (Fibonacci hashing: the high bits of
// the product mix all three coordinates).
inline std::uint64_t hashKey(PackedKey packed) {
  return packed * 0x9E3779B97F4A7C15ull;
}

// OcTree::coordToKeyChecked without its three calls to floor(): the same double
// arithmetic (coordinate * (1 / resolution), floored, shifted by the key
// offset), so the same keys, at a fraction of the cost per point.
class KeyQuantizer {
 public:
  explicit KeyQuantizer(const octomap::OcTree& tree)
      : factor_(1.0 / tree.getResolution()),
        max_key_(static_cast<int>(1u << (tree.getTreeDepth() - 1))) {}

  // False when a coordinate lies outside the tree's range (or is NaN).
  bool key(float x, float y, float z, octomap::OcTreeKey& key) const {
    return keyOf(x, key[0]) && keyOf(y, key[1]) && keyOf(z, key[2]);
  }

  // An interval [lo, hi] of coordinates that surely have key `key` along an
  // axis: the voxel's extent shrunk by a margin far above the rounding of
  // key(), so a point inside needs no key computation. Points in the margin
  // are simply keyed the exact way.
  void innerInterval(octomap::key_type key, float& lo, float& hi) const {
    const double resolution = 1.0 / factor_;
    const double low = (static_cast<int>(key) - max_key_) * resolution;
    const double margin = 1e-4 * resolution + 1e-6 * std::abs(low);
    lo = static_cast<float>(low + margin);
    hi = static_cast<float>(low + resolution - margin);
  }

 private:
  bool keyOf(float coordinate, octomap::key_type& key) const {
    const double scaled = factor_ * static_cast<double>(coordinate);
    // floor(scaled) + max_key in [0, 2 max_key) <=> scaled in [-max_key, max_key).
    if (!(scaled >= -max_key_ && scaled < max_key_)) return false;
    int floored = static_cast<int>(scaled);  // truncates towards zero
    floored -= scaled < floored;             // floor for negative non-integers
    key = static_cast<octomap::key_type>(floored + max_key_);
    return true;
  }

  double factor_;
  int max_key_;
};

}  // namespace hdr_stereo::mapping
