#include "hdr_stereo/stereo/speckle_filter.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace hdr_stereo {
namespace stereo {

int32_t SpeckleFilter::root(int32_t label) {
  int32_t r = label;
  while (parent_[r] != r) r = parent_[r];
  // Path compression: later look-ups of this chain take one step.
  while (parent_[label] != r) {
    const int32_t next = parent_[label];
    parent_[label] = r;
    label = next;
  }
  return r;
}

// The smaller root stays the root, so that every label's parent is smaller than
// the label itself and one pass in label order resolves all roots.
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
  run_begin_.clear();
  run_end_.clear();
  row_runs_.assign(1, 0);

  // Pass 1, per row: the runs (maximal horizontal stretches of valid pixels,
  // neighbours within max_diff), each a provisional label (its index); then
  // every run joined with each run above it that it overlaps and touches
  // somewhere within max_diff. Runs of both rows are in increasing x, so the
  // overlapping pairs come from one merge walk.
  parent_.clear();
  for (int y = 0; y < height; ++y) {
    const int16_t* row = disparity.ptr<int16_t>(y);
    const int32_t first = static_cast<int32_t>(run_begin_.size());
    int x = 0;
    while (x < width) {
      while (x < width && row[x] == invalid) ++x;
      if (x == width) break;
      const int begin = x;
      for (++x; x < width && row[x] != invalid && std::abs(row[x] - row[x - 1]) <= max_diff; ++x) {
      }
      parent_.push_back(static_cast<int32_t>(run_begin_.size()));
      run_begin_.push_back(begin);
      run_end_.push_back(x);
    }
    const int32_t end = static_cast<int32_t>(run_begin_.size());
    row_runs_.push_back(end);
    if (y == 0) continue;
    const int16_t* up = disparity.ptr<int16_t>(y - 1);
    int32_t a = first;             // this row's run
    int32_t b = row_runs_[y - 1];  // the row above's run
    const int32_t b_end = first;
    while (a < end && b < b_end) {
      const int lo = std::max(run_begin_[a], run_begin_[b]);
      const int hi = std::min(run_end_[a], run_end_[b]);
      if (lo < hi && root(a) != root(b)) {
        for (int xo = lo; xo < hi; ++xo) {
          if (std::abs(row[xo] - up[xo]) <= max_diff) {
            merge(a, b);
            break;
          }
        }
      }
      if (run_end_[a] < run_end_[b]) {
        ++a;
      } else {
        ++b;
      }
    }
  }

  // Pass 2: every run to its root (parents are smaller, so already resolved),
  // lengths summed into the roots; then per run whether its region goes.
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

}  // namespace stereo
}  // namespace hdr_stereo
