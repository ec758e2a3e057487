// The speckle filter against OpenCV's cv::filterSpeckles (the flood fill it
// replaces), pixel for pixel: random piecewise-constant disparity images with
// noise and holes, over region sizes and disparity steps, and a blob of known
// size on either side of the size limit.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

#include "hdr_stereo/stereo/speckle_filter.h"

namespace hdr_stereo::stereo {
namespace {

constexpr int16_t kInvalid = -16;

// Blocky disparities (nearest-neighbour upsampled noise, so regions of many
// sizes), fine noise on top, and invalid holes.
cv::Mat randomDisparity(cv::RNG& rng, int width, int height, int block, int noise,
                        double hole_fraction) {
  cv::Mat coarse(std::max(1, height / block), std::max(1, width / block), CV_16SC1);
  rng.fill(coarse, cv::RNG::UNIFORM, 0, 64 * 16);
  cv::Mat disparity;
  cv::resize(coarse, disparity, cv::Size(width, height), 0, 0, cv::INTER_NEAREST);
  cv::Mat fine(height, width, CV_16SC1);
  rng.fill(fine, cv::RNG::UNIFORM, -noise, noise + 1);
  disparity += fine;
  cv::Mat holes(height, width, CV_32FC1);
  rng.fill(holes, cv::RNG::UNIFORM, 0.0, 1.0);
  disparity.setTo(kInvalid, holes < hole_fraction);
  return disparity;
}

TEST(SpeckleFilter, EqualsOpenCvFilterSpeckles) {
  cv::RNG rng(20261215);
  SpeckleFilter filter;  // one instance: buffers reused across sizes
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int width = 1 + rng.uniform(0, 200);
    const int height = 1 + rng.uniform(0, 150);
    const int block = 1 + rng.uniform(0, 12);
    const int noise = rng.uniform(0, 16);
    const double holes = rng.uniform(0.0, 0.5);
    const int max_size = rng.uniform(0, 100);
    const int max_diff = rng.uniform(0, 2 * noise + 2);
    const cv::Mat input = randomDisparity(rng, width, height, block, noise, holes);
    cv::Mat expected = input.clone();
    cv::filterSpeckles(expected, kInvalid, max_size, max_diff);
    cv::Mat actual = input.clone();
    filter.apply(actual, kInvalid, max_size, max_diff);
    ASSERT_EQ(cv::countNonZero(actual != expected), 0)
        << "trial " << trial << ": " << width << "x" << height << ", max_size " << max_size
        << ", max_diff " << max_diff;
    // The trial removed something and kept something, or it tests little.
    if (cv::countNonZero(expected != input) > 0 && cv::countNonZero(expected != kInvalid) > 0) {
      ++compared;
    }
  }
  EXPECT_GT(compared, 50);  // 85 of the 200 with this seed
}

TEST(SpeckleFilter, RemovesRegionsUpToTheSizeLimitOnly) {
  // A 5x4 blob (20 pixels, one disparity) inside a large background region;
  // the blob's step to the background exceeds max_diff.
  cv::Mat disparity(40, 50, CV_16SC1, cv::Scalar(160));
  disparity(cv::Rect(10, 10, 5, 4)).setTo(480);
  // A diagonal chain is not 4-connected: these two pixels are two regions of 1.
  disparity.at<int16_t>(30, 30) = 800;
  disparity.at<int16_t>(31, 31) = 800;
  SpeckleFilter filter;
  cv::Mat kept = disparity.clone();
  filter.apply(kept, kInvalid, 19, 16);
  EXPECT_EQ(cv::countNonZero(kept == 480), 20);
  EXPECT_EQ(cv::countNonZero(kept == 800), 0);
  EXPECT_EQ(cv::countNonZero(kept == 160), 40 * 50 - 22);
  cv::Mat removed = disparity.clone();
  filter.apply(removed, kInvalid, 20, 16);
  EXPECT_EQ(cv::countNonZero(removed == 480), 0);
  EXPECT_EQ(cv::countNonZero(removed == kInvalid), 22);
  // With a step the neighbours may take, the blob joins the background.
  cv::Mat joined = disparity.clone();
  filter.apply(joined, kInvalid, 20, 320);
  EXPECT_EQ(cv::countNonZero(joined == 480), 20);
}

TEST(SpeckleFilter, RefusesOtherTypes) {
  SpeckleFilter filter;
  cv::Mat wrong(4, 4, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_THROW(filter.apply(wrong, kInvalid, 10, 1), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::stereo
