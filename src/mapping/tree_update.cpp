#include "hdr_stereo/mapping/tree_update.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace hdr_stereo::mapping {

namespace {

// Bit i of v moved to bit 3i (16 bits in, 48 out).
std::uint64_t spreadBits(std::uint64_t v) {
  v &= 0xffff;
  v = (v | (v << 16)) & 0x0000ff0000ffull;
  v = (v | (v << 8)) & 0x00f00f00f00full;
  v = (v | (v << 4)) & 0x0c30c30c30c3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

std::uint64_t compactBits(std::uint64_t v) {
  v &= 0x249249249249ull;
  v = (v | (v >> 2)) & 0x0c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x00f00f00f00full;
  v = (v | (v >> 8)) & 0x0000ff0000ffull;
  v = (v | (v >> 16)) & 0xffff;
  return v;
}

// Morton code whose octal digit at level l is the child index OctoMap takes
// at that level (x bit + 2 y bit + 4 z bit), so that sorted codes visit the
// tree depth first and consecutive keys share the longest possible path.
std::uint64_t mortonCode(PackedKey packed) {
  return spreadBits(packed) | (spreadBits(packed >> 16) << 1) | (spreadBits(packed >> 32) << 2);
}

octomap::OcTreeKey keyOfMorton(std::uint64_t code) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(compactBits(code)),
                            static_cast<octomap::key_type>(compactBits(code >> 1)),
                            static_cast<octomap::key_type>(compactBits(code >> 2)));
}

// LSD radix sort of 49-bit values (Morton code << 1 | occupied), 4 passes of 13 bits.
void radixSort(std::vector<std::uint64_t>& values, std::vector<std::uint64_t>& scratch) {
  constexpr int kBits = 13;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits;
  scratch.resize(values.size());
  std::vector<std::size_t> count(kBuckets);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = pass * kBits;
    std::fill(count.begin(), count.end(), 0);
    for (std::uint64_t v : values) ++count[(v >> shift) & (kBuckets - 1)];
    std::size_t sum = 0;
    for (std::size_t& c : count) {
      const std::size_t n = c;
      c = sum;
      sum += n;
    }
    for (std::uint64_t v : values) scratch[count[(v >> shift) & (kBuckets - 1)]++] = v;
    values.swap(scratch);
  }
}

// Inner node whose subtree got all its updates: prune it when its eight
// children are equal leaves, else give it its children's max occupancy (what
// OctoMap's non-lazy updateNode does on the way back up).
void finishInnerNode(octomap::OcTree& tree, octomap::OcTreeNode* node) {
  if (!tree.pruneNode(node)) node->updateOccupancyChildren();
}

}  // namespace

void applyUpdate(const CloudUpdate& update, octomap::OcTree& tree) {
  const std::size_t n = update.free_voxels.size() + update.hit_voxels.size();
  if (n == 0) return;
  thread_local std::vector<std::uint64_t> codes;
  thread_local std::vector<std::uint64_t> scratch;
  codes.clear();
  codes.reserve(n);
  for (PackedKey key : update.free_voxels) codes.push_back(mortonCode(key) << 1);
  for (PackedKey key : update.hit_voxels) codes.push_back((mortonCode(key) << 1) | 1);
  radixSort(codes, scratch);

  const unsigned depth_max = tree.getTreeDepth();  // 16
  if (tree.getRoot() == nullptr) {
    // Creates the root (not reachable otherwise); a zero update changes no value.
    tree.updateNode(keyOfMorton(codes.front() >> 1), 0.0f, true);
  }
  const float hit = tree.getProbHitLog();
  const float miss = tree.getProbMissLog();
  // Per-voxel hit log-odds (the depth model's), in the Morton order of the
  // hit entries of `codes`, read one after the other.
  thread_local std::vector<std::pair<std::uint64_t, float>> hit_values;
  hit_values.clear();
  const bool per_voxel_hits = !update.hit_log_odds.empty();
  if (per_voxel_hits) {
    for (std::size_t i = 0; i < update.hit_voxels.size(); ++i) {
      hit_values.emplace_back(mortonCode(update.hit_voxels[i]), update.hit_log_odds[i]);
    }
    std::sort(hit_values.begin(), hit_values.end());
  }
  std::size_t next_hit = 0;

  // path[d]: node at depth d on the path to the previous key; valid to depth_max.
  octomap::OcTreeNode* path[17];
  path[0] = tree.getRoot();
  std::uint64_t previous = 0;
  bool first = true;
  for (std::uint64_t entry : codes) {
    const std::uint64_t code = entry >> 1;
    const octomap::OcTreeKey key = keyOfMorton(code);
    // Depth down to which this key's path equals the previous one's.
    unsigned common = 0;
    if (!first) {
      const std::uint64_t diff = code ^ previous;
      const int highest = 63 - __builtin_clzll(diff);  // diff != 0: keys are distinct
      common = depth_max - 1 - static_cast<unsigned>(highest / 3);
      for (unsigned d = depth_max - 1; d > common; --d) finishInnerNode(tree, path[d]);
    }
    bool just_created = false;
    for (unsigned d = common; d < depth_max; ++d) {
      octomap::OcTreeNode* node = path[d];
      const unsigned pos = octomap::computeChildIdx(key, static_cast<int>(depth_max - 1 - d));
      bool created = false;
      if (!tree.nodeChildExists(node, pos)) {
        if (!tree.nodeHasChildren(node) && !just_created) {
          tree.expandNode(node);  // a pruned leaf: split it into 8 equal children
        } else {
          tree.createNodeChild(node, pos);
          created = true;
        }
      }
      path[d + 1] = tree.getNodeChild(node, pos);
      just_created = created;
    }
    float value = miss;
    if (entry & 1) value = per_voxel_hits ? hit_values[next_hit++].second : hit;
    tree.updateNodeLogOdds(path[depth_max], value);
    previous = code;
    first = false;
  }
  for (unsigned d = depth_max - 1; d + 1 > 0; --d) finishInnerNode(tree, path[d]);
}

}  // namespace hdr_stereo::mapping
