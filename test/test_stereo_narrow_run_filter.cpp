// The narrow-run filter alone, and in the block matcher: no valid run narrower
// than the window survives, and the matcher's output with the filter is its
// output without it, filtered.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/narrow_run_filter.h"

namespace hdr_stereo::stereo {
namespace {

constexpr int16_t kInvalid = -16;

// Widths of the maximal runs of valid (finite) pixels of each row.
std::vector<int> runWidths(const cv::Mat& disparity) {
  std::vector<int> widths;
  for (int y = 0; y < disparity.rows; ++y) {
    int run = 0;
    for (int x = 0; x <= disparity.cols; ++x) {
      if (x < disparity.cols && std::isfinite(disparity.at<float>(y, x))) {
        ++run;
      } else if (run > 0) {
        widths.push_back(run);
        run = 0;
      }
    }
  }
  return widths;
}

// A float disparity in 1/16 pixels (the matcher's own units), kInvalid where NaN.
cv::Mat sixteenths(const cv::Mat& disparity) {
  cv::Mat fixed(disparity.size(), CV_16SC1);
  for (int y = 0; y < fixed.rows; ++y) {
    for (int x = 0; x < fixed.cols; ++x) {
      const float d = disparity.at<float>(y, x);
      fixed.at<int16_t>(y, x) =
          std::isfinite(d) ? static_cast<int16_t>(std::lround(16.0f * d)) : kInvalid;
    }
  }
  return fixed;
}

TEST(NarrowRunFilter, DropsExactlyTheRunsNarrowerThanTheWidth) {
  // Runs of 3 (at the left edge), 5, 4 (at the right edge) and, on the second
  // row, one of the full width.
  const std::vector<int16_t> row0 = {7, 7, 7, kInvalid, 1, 2, 3, 4, 5, kInvalid, 9, 9, 9, 9};
  cv::Mat disparity(2, static_cast<int>(row0.size()), CV_16SC1, cv::Scalar(3));
  for (size_t x = 0; x < row0.size(); ++x) disparity.at<int16_t>(0, static_cast<int>(x)) = row0[x];
  cv::Mat filtered = disparity.clone();
  dropNarrowRuns(filtered, kInvalid, 5);
  for (int x = 0; x < disparity.cols; ++x) {
    const bool kept = x >= 4 && x <= 8;  // only the run of 5
    EXPECT_EQ(filtered.at<int16_t>(0, x), kept ? row0[x] : kInvalid) << "column " << x;
    EXPECT_EQ(filtered.at<int16_t>(1, x), 3) << "column " << x;
  }
  cv::Mat unchanged = disparity.clone();
  dropNarrowRuns(unchanged, kInvalid, 1);
  EXPECT_EQ(cv::countNonZero(unchanged != disparity), 0);
  cv::Mat wrong_type(2, 2, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(dropNarrowRuns(wrong_type, kInvalid, 5), std::invalid_argument);
}

// Random texture cut by textureless bands, so that matches come in runs of
// every width; left(x) = scene(x), right(x) = scene(x + shift).
void bandedPair(int shift, cv::Mat& left, cv::Mat& right) {
  cv::Mat scene(160, 420, CV_8UC1);
  cv::RNG rng(11);
  rng.fill(scene, cv::RNG::UNIFORM, 20, 236);
  cv::GaussianBlur(scene, scene, cv::Size(3, 3), 0.8);
  for (int x = 0; x < scene.cols;) {
    const int textured = rng.uniform(2, 30);
    const int flat = rng.uniform(15, 40);
    const int begin = std::min(scene.cols, x + textured);
    const int end = std::min(scene.cols, begin + flat);
    scene.colRange(begin, end).setTo(128);
    x = end;
  }
  left = scene.colRange(0, 400).clone();
  right = scene.colRange(shift, shift + 400).clone();
}

TEST(NarrowRunFilter, TheMatcherKeepsNoRunNarrowerThanItsWindow) {
  cv::Mat left, right;
  bandedPair(9, left, right);
  MatcherParams params;
  params.num_disparities = 32;
  params.drop_narrow_runs = false;
  const DisparityImage without = BlockMatcher(params).compute(left, right);
  params.drop_narrow_runs = true;
  const DisparityImage with = BlockMatcher(params).compute(left, right);

  const auto widths_without = runWidths(without.disparity);
  const auto widths_with = runWidths(with.disparity);
  int narrow_without = 0;
  for (int w : widths_without) narrow_without += w < params.window_size;
  ASSERT_GT(narrow_without, 0) << "the pair must give narrow runs for the filter to drop";
  for (int w : widths_with) EXPECT_GE(w, params.window_size);

  // With the filter: without it, then filtered (compared as 1/16 pixels).
  cv::Mat expected16 = sixteenths(without.disparity);
  dropNarrowRuns(expected16, kInvalid, params.window_size);
  EXPECT_EQ(cv::countNonZero(sixteenths(with.disparity) != expected16), 0);
  // The confidence is the matcher's own, filter or not.
  EXPECT_EQ(cv::countNonZero(with.confidence != without.confidence), 0);
}

}  // namespace
}  // namespace hdr_stereo::stereo
