#include "hdr_stereo/stereo/narrow_run_filter.h"

#include <algorithm>
#include <stdexcept>

namespace hdr_stereo::stereo {

void dropNarrowRuns(cv::Mat& disparity, int16_t invalid, int min_width) {
  if (disparity.type() != CV_16SC1) {
    throw std::invalid_argument("dropNarrowRuns: the disparity must be CV_16SC1");
  }
  if (min_width <= 1) return;
  const int width = disparity.cols;
  for (int y = 0; y < disparity.rows; ++y) {
    int16_t* row = disparity.ptr<int16_t>(y);
    int x = 0;
    while (x < width) {
      if (row[x] == invalid) {
        ++x;
        continue;
      }
      int end = x + 1;
      while (end < width && row[end] != invalid) ++end;
      if (end - x < min_width) std::fill(row + x, row + end, invalid);
      x = end;
    }
  }
}

}  // namespace hdr_stereo::stereo
