#include "hdr_stereo/stereo/prefilter.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>

namespace hdr_stereo::stereo {

namespace {

inline uint8_t bounded(int response, int cap) {
  return static_cast<uint8_t>(std::min(std::max(response, -cap), cap) + cap);
}

void xSobelRows(const cv::Mat& src, int cap, int row_begin, int row_end, cv::Mat& dst) {
  const int width = src.cols;
  const int last = src.rows - 1;
  for (int y = row_begin; y < row_end; ++y) {
    const uint8_t* up = src.ptr<uint8_t>(std::max(y - 1, 0));
    const uint8_t* mid = src.ptr<uint8_t>(y);
    const uint8_t* down = src.ptr<uint8_t>(std::min(y + 1, last));
    uint8_t* out = dst.ptr<uint8_t>(y);
    out[0] = out[width - 1] = static_cast<uint8_t>(cap);
    // Plain loop over int arithmetic: the compiler vectorises it.
    for (int x = 1; x < width - 1; ++x) {
      const int response =
          (up[x + 1] - up[x - 1]) + 2 * (mid[x + 1] - mid[x - 1]) + (down[x + 1] - down[x - 1]);
      out[x] = bounded(response, cap);
    }
  }
}

void normalizedRows(const cv::Mat& src, int size, int cap, int row_begin, int row_end,
                    cv::Mat& dst) {
  // Mean of the prefilter window from a box filter over the rows needed.
  const int half = size / 2;
  const int top = std::max(row_begin - half, 0);
  const int bottom = std::min(row_end + half, src.rows);
  cv::Mat sums;
  cv::boxFilter(src.rowRange(top, bottom), sums, CV_32S, cv::Size(size, size), cv::Point(-1, -1),
                false, cv::BORDER_REPLICATE);
  const int area = size * size;
  const int last = src.rows - 1;
  for (int y = row_begin; y < row_end; ++y) {
    const uint8_t* up = src.ptr<uint8_t>(std::max(y - 1, 0));
    const uint8_t* mid = src.ptr<uint8_t>(y);
    const uint8_t* down = src.ptr<uint8_t>(std::min(y + 1, last));
    const int32_t* sum = sums.ptr<int32_t>(y - top);
    uint8_t* out = dst.ptr<uint8_t>(y);
    for (int x = 0; x < src.cols; ++x) {
      const int left = mid[std::max(x - 1, 0)];
      const int right = mid[std::min(x + 1, src.cols - 1)];
      // Lightly smoothed centre (weights 4,1,1,1,1 / 8) minus the window mean.
      const int centre8 = 4 * mid[x] + left + right + up[x] + down[x];
      const int response = (centre8 * area - 8 * sum[x]) / (8 * area);
      out[x] = bounded(response, cap);
    }
  }
}

}  // namespace

void prefilterRows(const cv::Mat& src, Prefilter kind, int prefilter_size, int cap, int row_begin,
                   int row_end, cv::Mat& dst) {
  CV_Assert(src.type() == CV_8UC1 && dst.type() == CV_8UC1 && dst.size() == src.size());
  if (kind == Prefilter::kXSobel) {
    xSobelRows(src, cap, row_begin, row_end, dst);
  } else {
    normalizedRows(src, prefilter_size, cap, row_begin, row_end, dst);
  }
}

void prefilter(const cv::Mat& src, Prefilter kind, int prefilter_size, int cap, cv::Mat& dst) {
  CV_Assert(src.type() == CV_8UC1);
  dst.create(src.size(), CV_8UC1);
  cv::parallel_for_(
      cv::Range(0, src.rows),
      [&](const cv::Range& rows) {
        prefilterRows(src, kind, prefilter_size, cap, rows.start, rows.end, dst);
      },
      std::max(1, cv::getNumThreads()));
}

void clippedMaskRows(const cv::Mat& src, int black_level, int saturation_level, int row_begin,
                     int row_end, cv::Mat& dst) {
  // The width in a local: with src.cols in the loop condition the compiler
  // cannot rule out that the stores change it, and leaves the loop scalar.
  const int width = src.cols;
  for (int y = row_begin; y < row_end; ++y) {
    const uint8_t* in = src.ptr<uint8_t>(y);
    uint8_t* out = dst.ptr<uint8_t>(y);
    for (int x = 0; x < width; ++x) {
      out[x] = static_cast<uint8_t>((in[x] <= black_level) | (in[x] >= saturation_level));
    }
  }
}

void clippedMask(const cv::Mat& src, int black_level, int saturation_level, cv::Mat& dst) {
  CV_Assert(src.type() == CV_8UC1);
  dst.create(src.size(), CV_8UC1);
  clippedMaskRows(src, black_level, saturation_level, 0, src.rows, dst);
}

}  // namespace hdr_stereo::stereo
