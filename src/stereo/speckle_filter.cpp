#include "hdr_stereo/stereo/speckle_filter.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace hdr_stereo::stereo {

namespace {

// Bit i of the result: byte i of the 8 at p (each 0 or 1).
inline uint64_t packBytes(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof(v));
  // Each byte's bit moved to its own position of the top byte; no carries.
  return (v * 0x0102040810204080ull) >> 56;
}

// Bits of the flags (one 0/1 byte each, a multiple of 64), 64 per word.
void packFlags(const uint8_t* flags, int words, uint64_t* bits) {
  for (int w = 0; w < words; ++w) {
    uint64_t word = 0;
    for (int b = 0; b < 8; ++b) word |= packBytes(flags + 64 * w + 8 * b) << (8 * b);
    bits[w] = word;
  }
}

// First clear bit of bits at or after position from (bits beyond the row are clear).
inline int nextClear(const uint64_t* bits, int from) {
  int w = from / 64;
  uint64_t word = ~bits[w] & (~uint64_t{0} << (from % 64));
  while (word == 0) word = ~bits[++w];
  return 64 * w + __builtin_ctzll(word);
}

// Whether any bit in [begin, end) is set.
inline bool anySet(const uint64_t* bits, int begin, int end) {
  const int first = begin / 64;
  const int last = (end - 1) / 64;
  const uint64_t low = ~uint64_t{0} << (begin % 64);
  const uint64_t high = ~uint64_t{0} >> (63 - (end - 1) % 64);
  if (first == last) return (bits[first] & low & high) != 0;
  if (bits[first] & low) return true;
  for (int w = first + 1; w < last; ++w) {
    if (bits[w]) return true;
  }
  return (bits[last] & high) != 0;
}

}  // namespace

int32_t SpeckleFilter::root(int32_t run) {
  int32_t r = run;
  while (parent_[r] != r) r = parent_[r];
  // Path compression: later look-ups of this chain take one step.
  while (parent_[run] != r) {
    const int32_t next = parent_[run];
    parent_[run] = r;
    run = next;
  }
  return r;
}

// The smaller root stays the root, so that every run's parent is smaller than
// the run itself and one pass in run order resolves all roots.
void SpeckleFilter::merge(int32_t a, int32_t b) {
  a = root(a);
  b = root(b);
  if (a < b) {
    parent_[b] = a;
  } else if (b < a) {
    parent_[a] = b;
  }
}

void SpeckleFilter::apply(cv::Mat& disparity, int16_t invalid, int max_speckle_size, int max_diff) {
  if (disparity.type() != CV_16SC1) {
    throw std::invalid_argument("speckle filter: disparity must be CV_16SC1");
  }
  const int width = disparity.cols;
  const int height = disparity.rows;
  // Per-pixel conditions as 0/1 bytes (a loop the compiler vectorises), then
  // as bits, so that runs and joins are found a word at a time. One word more
  // than the row, all clear: every run ends inside the words.
  const int words = width / 64 + 1;
  flags_.assign(static_cast<size_t>(64) * words, 0);
  valid_bits_.assign(words, 0);
  joins_left_.assign(words, 0);
  joins_up_.assign(words, 0);
  run_begin_.clear();
  run_end_.clear();
  row_runs_.assign(1, 0);
  parent_.clear();

  // Pass 1, per row: the runs (maximal horizontal stretches of valid pixels,
  // neighbours within max_diff), each a provisional label (its index); then
  // every run joined with each run above it that it overlaps and touches
  // somewhere within max_diff. Runs of both rows are in increasing x, so the
  // overlapping pairs come from one merge walk.
  uint8_t* flags = flags_.data();
  for (int y = 0; y < height; ++y) {
    const int16_t* row = disparity.ptr<int16_t>(y);
    for (int x = 0; x < width; ++x) flags[x] = row[x] != invalid;
    packFlags(flags, words, valid_bits_.data());
    // Joined to the left neighbour: both valid, within max_diff.
    flags[0] = 0;
    for (int x = 1; x < width; ++x) {
      flags[x] = (row[x] != invalid) & (row[x - 1] != invalid) &
                 (std::abs(row[x] - row[x - 1]) <= max_diff);
    }
    packFlags(flags, words, joins_left_.data());

    // A run begins at a valid pixel not joined to its left neighbour and
    // ends at the first pixel after it that is not joined.
    const int32_t first = static_cast<int32_t>(run_begin_.size());
    for (int w = 0; w < words; ++w) {
      uint64_t begins = valid_bits_[w] & ~joins_left_[w];
      while (begins != 0) {
        const int begin = 64 * w + __builtin_ctzll(begins);
        begins &= begins - 1;
        parent_.push_back(static_cast<int32_t>(run_begin_.size()));
        run_begin_.push_back(begin);
        run_end_.push_back(nextClear(joins_left_.data(), begin + 1));
      }
    }
    const int32_t end = static_cast<int32_t>(run_begin_.size());
    row_runs_.push_back(end);
    if (y == 0) continue;

    // Joined to the pixel above: both valid, within max_diff.
    const int16_t* up = disparity.ptr<int16_t>(y - 1);
    for (int x = 0; x < width; ++x) {
      flags[x] = (row[x] != invalid) & (up[x] != invalid) & (std::abs(row[x] - up[x]) <= max_diff);
    }
    packFlags(flags, words, joins_up_.data());
    int32_t a = first;             // this row's run
    int32_t b = row_runs_[y - 1];  // the row above's run
    const int32_t b_end = first;
    while (a < end && b < b_end) {
      const int lo = std::max(run_begin_[a], run_begin_[b]);
      const int hi = std::min(run_end_[a], run_end_[b]);
      if (lo < hi && anySet(joins_up_.data(), lo, hi)) merge(a, b);
      if (run_end_[a] < run_end_[b]) {
        ++a;
      } else {
        ++b;
      }
    }
  }

  // Pass 2: every run to its root (parents are smaller, so already resolved),
  // lengths summed into the roots.
  const int32_t count = static_cast<int32_t>(run_begin_.size());
  size_.resize(count);
  for (int32_t run = 0; run < count; ++run) size_[run] = run_end_[run] - run_begin_[run];
  for (int32_t run = 0; run < count; ++run) {
    const int32_t r = parent_[parent_[run]];
    parent_[run] = r;
    if (r != run) size_[r] += size_[run];
  }

  // Pass 3: the runs of small regions invalid.
  for (int y = 0; y < height; ++y) {
    int16_t* row = disparity.ptr<int16_t>(y);
    for (int32_t run = row_runs_[y]; run < row_runs_[y + 1]; ++run) {
      if (size_[parent_[run]] <= max_speckle_size) {
        std::fill(row + run_begin_[run], row + run_end_[run], invalid);
      }
    }
  }
}

}  // namespace hdr_stereo::stereo
