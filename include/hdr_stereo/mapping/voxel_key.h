#pragma once

// OcTreeKey.h uses size_t, uint16_t and std::vector without including them.
#include <cstddef>
#include <cstdint>
#include <vector>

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

}  // namespace hdr_stereo::mapping
