// The SAD kernel's instruction-set paths (portable, SSE2, AVX2, AVX-512BW) against each
// other, bit for bit: disparity and confidence of every pixel, on the Middlebury
// pairs and on random images, over the matcher's parameter space. The portable
// path is the reference (plain C++); each SIMD path this CPU runs must equal it.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo {
namespace stereo {
namespace {

using Pair = std::pair<cv::Mat, cv::Mat>;

std::vector<SadKernel> simdKernels() {
  std::vector<SadKernel> kernels;
  for (SadKernel k : {SadKernel::kSse2, SadKernel::kAvx2, SadKernel::kAvx512}) {
    if (sadKernelAvailable(k)) kernels.push_back(k);
  }
  return kernels;
}

// Number of pixels whose disparity or confidence differ in their bits (NaN == NaN).
int differingPixels(const DisparityImage& a, const DisparityImage& b) {
  EXPECT_EQ(a.disparity.size(), b.disparity.size());
  int differing = 0;
  for (int y = 0; y < a.disparity.rows; ++y) {
    const float* da = a.disparity.ptr<float>(y);
    const float* db = b.disparity.ptr<float>(y);
    const float* ca = a.confidence.ptr<float>(y);
    const float* cb = b.confidence.ptr<float>(y);
    for (int x = 0; x < a.disparity.cols; ++x) {
      if (std::memcmp(da + x, db + x, sizeof(float)) != 0 ||
          std::memcmp(ca + x, cb + x, sizeof(float)) != 0) {
        ++differing;
      }
    }
  }
  return differing;
}

// Every SIMD path against the portable one on one pair; returns the valid
// count of the reference, so the caller can check the comparison was not vacuous.
int expectPathsAgree(const Pair& pair, MatcherParams params, const std::string& what) {
  params.sad_kernel = SadKernel::kPortable;
  const DisparityImage reference = BlockMatcher(params).compute(pair.first, pair.second);
  for (SadKernel kernel : simdKernels()) {
    params.sad_kernel = kernel;
    BlockMatcher matcher(params);
    EXPECT_EQ(matcher.sadKernel(), kernel);
    const DisparityImage result = matcher.compute(pair.first, pair.second);
    EXPECT_EQ(differingPixels(reference, result), 0) << sadKernelName(kernel) << ", " << what;
  }
  return cv::countNonZero(reference.disparity == reference.disparity);  // not NaN
}

std::vector<Pair> middleburyPairs() {
  std::vector<Pair> pairs;
  for (const char* scene : {"Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"}) {
    const std::string dir = std::string(HDR_STEREO_DATA_DIR) + "/middlebury/" + scene + "/";
    const cv::Mat left = cv::imread(dir + "view1.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(dir + "view5.png", cv::IMREAD_GRAYSCALE);
    if (!left.empty() && !right.empty()) pairs.emplace_back(left, right);
  }
  return pairs;
}

TEST(SadKernel, AutoIsAvailableAndNamed) {
  EXPECT_TRUE(sadKernelAvailable(SadKernel::kAuto));
  EXPECT_TRUE(sadKernelAvailable(SadKernel::kPortable));
  const SadKernel chosen = resolveSadKernel(SadKernel::kAuto);
  EXPECT_NE(chosen, SadKernel::kAuto);
  EXPECT_TRUE(sadKernelAvailable(chosen));
  EXPECT_EQ(BlockMatcher().sadKernel(), chosen);
  std::cout << "kAuto runs " << sadKernelName(chosen) << " (HDR_STEREO_SAD_KERNEL="
            << (std::getenv("HDR_STEREO_SAD_KERNEL") ? std::getenv("HDR_STEREO_SAD_KERNEL") : "")
            << ")\n";
#if defined(__x86_64__)
  EXPECT_TRUE(sadKernelAvailable(SadKernel::kSse2));
#endif
  // HDR_STEREO_SAD_KERNEL forces a path (run this test with each name, as
  // doc/stereo.md does); unset, kAuto takes the widest this CPU has.
  const char* forced = std::getenv("HDR_STEREO_SAD_KERNEL");
  if (forced != nullptr && *forced != '\0' && std::string(forced) != "auto") {
    EXPECT_EQ(std::string(sadKernelName(chosen)), forced);
  } else {
    SadKernel widest = SadKernel::kPortable;
    for (SadKernel k : {SadKernel::kSse2, SadKernel::kAvx2, SadKernel::kAvx512}) {
      if (sadKernelAvailable(k)) widest = k;
    }
    EXPECT_EQ(chosen, widest);
  }
}

TEST(SadKernel, PathsAgreeBitForBitOnMiddlebury) {
  const std::vector<Pair> pairs = middleburyPairs();
  ASSERT_EQ(pairs.size(), 6u) << "Middlebury pairs missing under " HDR_STEREO_DATA_DIR;
  if (simdKernels().empty()) GTEST_SKIP() << "no SIMD path on this CPU";
  for (size_t i = 0; i < pairs.size(); ++i) {
    for (int window : {11, 15}) {
      for (bool checks : {true, false}) {
        MatcherParams params;
        params.window_size = window;
        params.num_disparities = 64;
        params.left_right_check = checks;
        params.border_search = checks;
        params.threads = 1;
        const std::string what = "pair " + std::to_string(i) + ", window " +
                                 std::to_string(window) + (checks ? ", lr+border" : ", none");
        EXPECT_GT(expectPathsAgree(pairs[i], params, what), pairs[i].first.total() / 3) << what;
      }
    }
  }
}

TEST(SadKernel, PathsAgreeBitForBitOnRandomImagesAndParameters) {
  if (simdKernels().empty()) GTEST_SKIP() << "no SIMD path on this CPU";
  cv::RNG rng(20260115);
  int compared = 0;
  long valid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    // A random scene (noise of random smoothness, some flat and clipped
    // patches), the right view shifted by a random disparity plus noise.
    const int width = rng.uniform(96, 400);
    const int height = rng.uniform(40, 160);
    cv::Mat scene(height, width + 80, CV_8UC1);
    rng.fill(scene, cv::RNG::UNIFORM, 0, 256);
    const int blur = 1 + 2 * rng.uniform(0, 3);
    cv::GaussianBlur(scene, scene, cv::Size(blur, blur), 0);
    scene(cv::Rect(rng.uniform(0, width / 2), 0, 20, height / 2)).setTo(255);
    scene(cv::Rect(rng.uniform(0, width / 2), height / 2, 20, height / 2)).setTo(0);
    const int shift = rng.uniform(0, 40);
    cv::Mat left = scene.colRange(40, 40 + width).clone();
    cv::Mat right = scene.colRange(40 - shift / 2, 40 - shift / 2 + width).clone();
    cv::Mat noise(right.size(), CV_8UC1);
    rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
    right += noise;

    MatcherParams params;
    params.window_size = 5 + 2 * rng.uniform(0, 9);   // 5..21
    params.num_disparities = 16 * rng.uniform(1, 9);  // 16..128: odd and even register counts
    params.min_disparity = rng.uniform(-20, 20);
    params.prefilter_cap = std::min(31, 32767 / (2 * params.window_size * params.window_size));
    params.prefilter = rng.uniform(0, 2) == 0 ? Prefilter::kXSobel : Prefilter::kNormalizedResponse;
    params.texture_threshold = rng.uniform(0, 200);
    params.uniqueness_ratio = rng.uniform(0, 3) == 0 ? 0.0 : rng.uniform(0.0, 40.0);
    params.left_right_check = rng.uniform(0, 2) == 1;
    params.left_right_max_diff = rng.uniform(0, 3);
    params.subpixel = rng.uniform(0, 4) != 0;
    params.border_search = rng.uniform(0, 2) == 1;
    params.min_border_disparities = std::min(params.num_disparities, rng.uniform(2, 32));
    params.speckle_size = rng.uniform(0, 2) == 0 ? 0 : 50;
    params.max_clipped_fraction = rng.uniform(0.0, 1.0);
    params.threads = rng.uniform(1, 4);
    if (width < params.window_size + params.num_disparities) continue;
    ASSERT_EQ(params.validate(), "");
    const std::string what = "trial " + std::to_string(trial) + ": " + std::to_string(width) + "x" +
                             std::to_string(height) + ", window " +
                             std::to_string(params.window_size) + ", disparities " +
                             std::to_string(params.min_disparity) + "+" +
                             std::to_string(params.num_disparities);
    valid += expectPathsAgree({left, right}, params, what);
    ++compared;
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace stereo
}  // namespace hdr_stereo
