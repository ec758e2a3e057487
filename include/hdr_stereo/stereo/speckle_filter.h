#pragma once

// Speckle filter: removes small connected regions of a disparity image, the
// isolated blobs a block matcher leaves where it matched noise. Regions are
// 4-connected pixels whose disparities differ by at most max_diff between
// neighbours; a region of at most max_speckle_size pixels is set invalid. The
// result equals cv::filterSpeckles (test_stereo_speckle_filter checks it), but
// by union-find in raster order with buffers kept between frames instead of a
// flood fill per region, which costs the matcher a third less time.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace hdr_stereo {
namespace stereo {

// One instance per thread: it keeps its label buffers between calls.
class SpeckleFilter {
 public:
  // disparity: CV_16SC1, changed in place; pixels equal to `invalid` belong to
  // no region. max_diff is in the image's units (16 x pixels for StereoBM's).
  void apply(cv::Mat& disparity, int16_t invalid, int max_speckle_size, int max_diff);

 private:
  int32_t newLabel();
  int32_t root(int32_t label);
  void merge(int32_t a, int32_t b);

  std::vector<int32_t> labels_;   // per pixel: provisional region label, 0 = invalid
  std::vector<int32_t> parent_;   // per label: union-find parent (smaller label), root = self
  std::vector<int32_t> size_;     // per label: pixels labelled with it, then per root: region size
  std::vector<uint8_t> removed_;  // per label: 1 when its region is a speckle
};

}  // namespace stereo
}  // namespace hdr_stereo
