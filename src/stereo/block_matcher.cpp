#include "hdr_stereo/stereo/block_matcher.h"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/stereo/matcher_ranges.h"
#include "hdr_stereo/stereo/narrow_run_filter.h"
#include "hdr_stereo/stereo/prefilter.h"
#include "sad_kernel.h"

namespace hdr_stereo::stereo {

namespace {

// Below this, a band's start-up (window rows summed from scratch) costs more than it gains.
constexpr int kMinBandRows = 32;

// NaN is outside too.
template <typename T>
bool outside(T value, const common::ParameterRange& range) {
  return !(value >= range.min && value <= range.max);
}

}  // namespace

std::string MatcherParams::validate() const {
  using namespace ranges;
  // "[lo, hi]" of a range, its bounds as T.
  auto in = [](const ParameterRange& r, auto as) {
    std::ostringstream text;
    text << "[" << static_cast<decltype(as)>(r.min) << ", " << static_cast<decltype(as)>(r.max)
         << "]";
    return text.str();
  };
  std::ostringstream error;
  if (outside(window_size, kWindowSize) || !isOddWindow(window_size)) {
    error << "window_size = " << window_size << " must be odd in " << in(kWindowSize, 0)
          << " pixels";
  } else if (outside(min_disparity, kMinDisparity)) {
    error << "min_disparity = " << min_disparity << " must lie in " << in(kMinDisparity, 0)
          << " pixels";
  } else if (outside(num_disparities, kNumDisparities) || !isDisparityMultiple(num_disparities)) {
    error << "num_disparities = " << num_disparities << " must be a multiple of " << kDisparityStep
          << " in " << in(kNumDisparities, 0) << " pixels";
  } else if (outside(prefilter_size, kPrefilterSize) || !isOddWindow(prefilter_size)) {
    error << "prefilter_size = " << prefilter_size << " must be odd in " << in(kPrefilterSize, 0)
          << " pixels";
  } else if (outside(prefilter_cap, kPrefilterCap)) {
    error << "prefilter_cap = " << prefilter_cap << " must lie in " << in(kPrefilterCap, 0)
          << " grey levels";
  } else if (prefilter_cap > maxPrefilterCap(window_size)) {
    error << "prefilter_cap = " << prefilter_cap << " must be at most "
          << maxPrefilterCap(window_size) << " for window_size " << window_size << " (16-bit SAD)";
  } else if (outside(texture_threshold, kTextureThreshold)) {
    error << "texture_threshold = " << texture_threshold << " must lie in "
          << in(kTextureThreshold, 0.0);
  } else if (outside(uniqueness_ratio, kUniquenessRatio)) {
    error << "uniqueness_ratio = " << uniqueness_ratio << " must lie in "
          << in(kUniquenessRatio, 0.0) << " %";
  } else if (outside(left_right_max_diff, kLeftRightMaxDiff)) {
    error << "left_right_max_diff = " << left_right_max_diff << " must lie in "
          << in(kLeftRightMaxDiff, 0) << " pixels";
  } else if (outside(speckle_size, kSpeckleSize)) {
    error << "speckle_size = " << speckle_size << " must lie in " << in(kSpeckleSize, 0)
          << " pixels";
  } else if (outside(speckle_range, kSpeckleRange)) {
    error << "speckle_range = " << speckle_range << " must lie in " << in(kSpeckleRange, 0.0)
          << " pixels";
  } else if (outside(black_level, kBlackLevel)) {
    error << "black_level = " << black_level << " must lie in " << in(kBlackLevel, 0)
          << " grey levels (-1: none)";
  } else if (outside(saturation_level, kSaturationLevel) || saturation_level <= black_level) {
    error << "saturation_level = " << saturation_level << " must lie in [black_level + 1, "
          << static_cast<int>(kSaturationLevel.max) << "] grey levels (256: none)";
  } else if (outside(max_clipped_fraction, kMaxClippedFraction)) {
    error << "max_clipped_fraction = " << max_clipped_fraction << " must lie in "
          << in(kMaxClippedFraction, 0.0);
  } else if (outside(min_border_disparities, kMinBorderDisparities) ||
             min_border_disparities > num_disparities) {
    error << "min_border_disparities = " << min_border_disparities << " must lie in ["
          << static_cast<int>(kMinBorderDisparities.min) << ", num_disparities] pixels";
  } else if (outside(threads, kThreads)) {
    error << "threads = " << threads << " must lie in " << in(kThreads, 0)
          << " (0: OpenCV's thread count)";
  }
  return error.str();
}

BlockMatcher::BlockMatcher(const MatcherParams& params) {
  setParams(params);
}

void BlockMatcher::setParams(const MatcherParams& params) {
  const std::string error = params.validate();
  if (!error.empty()) throw std::invalid_argument("block matcher: " + error);
  kernel_ = resolveSadKernel(params.sad_kernel);
  params_ = params;
}

DisparityImage BlockMatcher::compute(const cv::Mat& left, const cv::Mat& right) {
  DisparityImage result;
  compute(left, right, result);
  return result;
}

void BlockMatcher::compute(const cv::Mat& left, const cv::Mat& right, DisparityImage& result) {
  const MatcherParams& p = params_;
  if (left.type() != CV_8UC1 || right.type() != CV_8UC1) {
    throw std::invalid_argument("block matcher: left and right must be 8-bit single-channel");
  }
  if (left.size() != right.size()) {
    std::ostringstream error;
    error << "block matcher: left is " << left.cols << "x" << left.rows << ", right is "
          << right.cols << "x" << right.rows;
    throw std::invalid_argument(error.str());
  }
  if (left.cols < p.window_size || left.rows < p.window_size) {
    throw std::invalid_argument("block matcher: image smaller than the correlation window");
  }
  const int half = p.window_size / 2;
  const int width = left.cols;
  const int height = left.rows;
  const int threads = p.threads > 0 ? p.threads : std::max(1, cv::getNumThreads());

  // Both prefilters and the clipped mask in one parallel pass over row stripes.
  left_prefiltered_.create(left.size(), CV_8UC1);
  right_prefiltered_.create(right.size(), CV_8UC1);
  left_clipped_.create(left.size(), CV_8UC1);
  cv::parallel_for_(
      cv::Range(0, height),
      [&](const cv::Range& rows) {
        prefilterRows(left, p.prefilter, p.prefilter_size, p.prefilter_cap, rows.start, rows.end,
                      left_prefiltered_);
        prefilterRows(right, p.prefilter, p.prefilter_size, p.prefilter_cap, rows.start, rows.end,
                      right_prefiltered_);
        clippedMaskRows(left, p.black_level, p.saturation_level, rows.start, rows.end,
                        left_clipped_);
      },
      std::max(1, std::min(threads, height / kMinBandRows)));
  // The right image padded with "no response" so that every column's disparity
  // range can be read without bounds checks; padded columns never yield a match.
  const int pad_left = std::max(0, p.min_disparity + p.num_disparities - 1);
  const int pad_right = std::max(0, -p.min_disparity) + 16;
  cv::copyMakeBorder(right_prefiltered_, right_padded_, 0, 0, pad_left, pad_right,
                     cv::BORDER_CONSTANT, cv::Scalar(p.prefilter_cap));

  const int16_t invalid = static_cast<int16_t>(16 * (p.min_disparity - 1));
  disparity16_.create(height, width, CV_16SC1);
  result.confidence.create(height, width, CV_32FC1);
  disparity16_.rowRange(0, half).setTo(invalid);
  disparity16_.rowRange(height - half, height).setTo(invalid);
  result.confidence.rowRange(0, half).setTo(0.0f);
  result.confidence.rowRange(height - half, height).setTo(0.0f);

  SadKernelConfig config;
  config.kernel = kernel_;
  config.window_size = p.window_size;
  config.min_disparity = p.min_disparity;
  config.num_disparities = p.num_disparities;
  config.cap = p.prefilter_cap;
  config.texture_threshold = p.texture_threshold;
  config.uniqueness_ratio = p.uniqueness_ratio;
  config.left_right_check = p.left_right_check;
  config.left_right_max_diff = p.left_right_max_diff;
  config.subpixel = p.subpixel;
  config.border_search = p.border_search;
  config.min_border_disparities = p.min_border_disparities;
  config.max_clipped_count =
      static_cast<int>(std::floor(p.max_clipped_fraction * p.window_size * p.window_size));

  // Row bands, each with its own running sums: the bands are independent.
  const int rows = height - 2 * half;
  const int bands = std::max(1, std::min(threads, rows / kMinBandRows));
  cv::Mat& confidence = result.confidence;
  cv::parallel_for_(
      cv::Range(0, bands),
      [&](const cv::Range& range) {
        for (int band = range.start; band < range.end; ++band) {
          const int begin = half + rows * band / bands;
          const int end = half + rows * (band + 1) / bands;
          matchRowBand(config, left_prefiltered_, right_padded_, pad_left, left_clipped_, begin,
                       end, disparity16_, confidence);
        }
      },
      bands);

  if (p.speckle_size > 0) {
    speckle_filter_.apply(disparity16_, invalid, p.speckle_size,
                          static_cast<int>(std::lround(16.0 * p.speckle_range)));
  }

  if (p.drop_narrow_runs) dropNarrowRuns(disparity16_, invalid, p.window_size);

  result.disparity.create(height, width, CV_32FC1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  uint32_t nan_bits;
  std::memcpy(&nan_bits, &nan, sizeof(nan_bits));
  cv::parallel_for_(
      cv::Range(0, height),
      [&](const cv::Range& rows) {
        for (int y = rows.start; y < rows.end; ++y) {
          const int16_t* in = disparity16_.ptr<int16_t>(y);
          float* out = result.disparity.ptr<float>(y);
          // NaN where invalid by a bit mask: GCC leaves the loop scalar for
          // `invalid ? nan : value`. The captures copied: the byte copies could alias them.
          const int columns = width;
          const int16_t none_value = invalid;
          const uint32_t nan_pattern = nan_bits;
          for (int x = 0; x < columns; ++x) {
            const float scaled = static_cast<float>(in[x]) * (1.0f / 16.0f);
            uint32_t bits;
            std::memcpy(&bits, &scaled, sizeof(bits));
            const uint32_t none = 0u - static_cast<uint32_t>(in[x] == none_value);
            bits = (bits & ~none) | (nan_pattern & none);
            std::memcpy(&out[x], &bits, sizeof(bits));
          }
        }
      },
      bands);
}

}  // namespace hdr_stereo::stereo
