#pragma once

// Speckle filter: removes small connected regions of a disparity image, the
// isolated blobs a block matcher leaves where it matched noise. Regions are
// 4-connected pixels whose disparities differ by at most max_diff between
// neighbours; a region of at most max_speckle_size pixels is set invalid. The
// result equals cv::filterSpeckles (test_stereo_speckle_filter checks it), but
// by union-find in raster order with buffers kept between frames instead of a
// flood fill per region: over runs (a row's stretches of connected pixels)
// rather than pixels, so that the per-pixel work is a compare, and regions are
// joined once per pair of overlapping runs of consecutive rows.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace hdr_stereo::stereo {

// One instance per thread: it keeps its label buffers between calls.
class SpeckleFilter {
 public:
  // disparity: CV_16SC1, changed in place; pixels equal to `invalid` belong to
  // no region. max_diff is in the image's units (16 x pixels for StereoBM's).
  void apply(cv::Mat& disparity, int16_t invalid, int max_speckle_size, int max_diff);

 private:
  int32_t root(int32_t run);
  void merge(int32_t a, int32_t b);

  // Runs: maximal horizontal stretches of one row's valid pixels whose
  // neighbours differ by at most max_diff, numbered in raster order.
  std::vector<int32_t> run_begin_, run_end_;  // per run: its columns [begin, end)
  std::vector<int32_t> row_runs_;             // per row y: runs [row_runs_[y], row_runs_[y + 1])
  // Per pixel of the current row: a condition as 0/1 bytes, then as bits (64 a word).
  std::vector<uint8_t> flags_;
  std::vector<uint64_t> valid_bits_, joins_left_, joins_up_;
  std::vector<int32_t> parent_;  // per run: union-find parent (a smaller run), root = self
  std::vector<int32_t> size_;    // per run: its length, then per root: the region's size
};

}  // namespace hdr_stereo::stereo
