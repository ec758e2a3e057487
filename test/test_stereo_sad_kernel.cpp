// The SAD kernel's instruction-set paths (portable, SSE2, AVX2, AVX-512BW, NEON) against each
// other, bit for bit: disparity and confidence of every pixel, on the Middlebury
// pairs and on random images, over the matcher's parameter space. The portable
// path is the reference (plain C++); each SIMD path this CPU runs must equal it.
// And every path against a direct implementation of the matcher's rules (each
// window's SAD summed from scratch, no incremental sums, no SIMD, no shared
// code but the prefilter), so that a faster kernel cannot change the output.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "grey_image.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/prefilter.h"

namespace hdr_stereo::stereo {
namespace {

using Pair = std::pair<cv::Mat, cv::Mat>;

std::vector<SadKernel> simdKernels() {
  std::vector<SadKernel> kernels;
  for (SadKernel k : {SadKernel::kSse2, SadKernel::kAvx2, SadKernel::kAvx512, SadKernel::kNeon}) {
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
    const cv::Mat left = test::readGreyImage(dir + "view1.png");
    const cv::Mat right = test::readGreyImage(dir + "view5.png");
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
#if defined(__aarch64__)
  EXPECT_TRUE(sadKernelAvailable(SadKernel::kNeon));
#endif
  // HDR_STEREO_SAD_KERNEL forces a path (run this test with each name, as
  // doc/stereo.md does); unset, kAuto takes the widest this CPU has.
  const char* forced = std::getenv("HDR_STEREO_SAD_KERNEL");
  if (forced != nullptr && *forced != '\0' && std::string(forced) != "auto") {
    EXPECT_EQ(std::string(sadKernelName(chosen)), forced);
  } else {
    SadKernel widest = SadKernel::kPortable;
    for (SadKernel k : {SadKernel::kSse2, SadKernel::kAvx2, SadKernel::kAvx512, SadKernel::kNeon}) {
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

// A random scene (noise of random smoothness, a clipped white patch of
// `patch_width` in the upper half and, with `dark_patch`, a black one in the
// lower), the right view shifted by a random disparity plus noise.
std::pair<cv::Mat, cv::Mat> randomPair(cv::RNG& rng, int width, int height, int patch_width,
                                       bool dark_patch) {
  cv::Mat scene(height, width + 80, CV_8UC1);
  rng.fill(scene, cv::RNG::UNIFORM, 0, 256);
  const int blur = 1 + 2 * rng.uniform(0, 3);
  cv::GaussianBlur(scene, scene, cv::Size(blur, blur), 0);
  scene(cv::Rect(rng.uniform(0, width / 2), 0, patch_width, height / 2)).setTo(255);
  if (dark_patch) {
    scene(cv::Rect(rng.uniform(0, width / 2), height / 2, patch_width, height / 2)).setTo(0);
  }
  const int shift = rng.uniform(0, 40);
  cv::Mat left = scene.colRange(40, 40 + width).clone();
  cv::Mat right = scene.colRange(40 - shift / 2, 40 - shift / 2 + width).clone();
  cv::Mat noise(right.size(), CV_8UC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
  right += noise;
  return {left, right};
}

TEST(SadKernel, PathsAgreeBitForBitOnRandomImagesAndParameters) {
  if (simdKernels().empty()) GTEST_SKIP() << "no SIMD path on this CPU";
  cv::RNG rng(20260115);
  int compared = 0;
  long valid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int width = rng.uniform(96, 400);
    const int height = rng.uniform(40, 160);
    const auto [left, right] = randomPair(rng, width, height, 20, true);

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

// FNV-1a over the bytes of a matrix, continuing from `h`.
uint64_t hashBytes(const cv::Mat& m, uint64_t h) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const auto* p = c.ptr<uint8_t>();
  for (size_t i = 0; i < c.total() * c.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// The chosen path's disparities and confidences on the Middlebury pairs and on
// random pairs and parameters, as one digest: printed, and compared with
// HDR_STEREO_SAD_DIGEST when that is set. scripts/check_aarch64 runs this test
// on the x86-64 build (its widest path), then on the AArch64 build under qemu
// (NEON) with the x86 digest: NEON against the x86 paths bit for bit, not only
// against the portable path of its own build.
TEST(SadKernel, DigestAgreesAcrossMachines) {
  const std::vector<Pair> pairs = middleburyPairs();
  ASSERT_EQ(pairs.size(), 6u) << "Middlebury pairs missing under " HDR_STEREO_DATA_DIR;
  uint64_t h = 1469598103934665603ull;
  long valid = 0;
  auto add = [&](const Pair& pair, const MatcherParams& params) {
    const DisparityImage result = BlockMatcher(params).compute(pair.first, pair.second);
    h = hashBytes(result.confidence, hashBytes(result.disparity, h));
    valid += cv::countNonZero(result.disparity == result.disparity);
  };
  for (const Pair& pair : pairs) {
    for (int disparities : {64, 128}) {
      for (bool checks : {true, false}) {
        MatcherParams params;
        params.window_size = 11;
        params.num_disparities = disparities;
        params.left_right_check = checks;
        params.border_search = checks;
        params.threads = 1;
        add(pair, params);
      }
    }
  }
  cv::RNG rng(20261224);
  for (int trial = 0; trial < 20; ++trial) {
    const int width = rng.uniform(160, 320);
    const int height = rng.uniform(40, 120);
    const Pair pair = randomPair(rng, width, height, 20, true);
    MatcherParams params;
    params.window_size = 5 + 2 * rng.uniform(0, 9);
    params.num_disparities = 16 * rng.uniform(1, 9);
    params.min_disparity = rng.uniform(-20, 20);
    params.prefilter_cap = std::min(31, 32767 / (2 * params.window_size * params.window_size));
    params.uniqueness_ratio = rng.uniform(0, 3) == 0 ? 0.0 : rng.uniform(0.0, 40.0);
    params.left_right_check = rng.uniform(0, 2) == 1;
    params.border_search = rng.uniform(0, 2) == 1;
    params.min_border_disparities = std::min(params.num_disparities, 16);
    params.speckle_size = rng.uniform(0, 2) == 0 ? 0 : 50;
    params.threads = 1;
    if (width < params.window_size + params.num_disparities) continue;
    ASSERT_EQ(params.validate(), "");
    add(pair, params);
  }
  EXPECT_GT(valid, 0);
  char digest[17];
  std::snprintf(digest, sizeof(digest), "%016llx", static_cast<unsigned long long>(h));
  std::cout << "sad digest " << digest << " (" << sadKernelName(resolveSadKernel(SadKernel::kAuto))
            << ")\n";
  const char* expected = std::getenv("HDR_STEREO_SAD_DIGEST");
  if (expected != nullptr && *expected != '\0') {
    EXPECT_EQ(std::string(digest), expected);
  }
}

// The matcher's rules, written out directly (doc/stereo.md, "Matching"):
// SAD over the window of the prefiltered images (the right one "no response",
// cap, outside the image), texture energy with the clipped rule, winner = the
// first smallest cost, StereoBM's uniqueness test, the border search's cut-off,
// the equiangular subpixel fit (exact integer division), the left-right check
// (the right pixel's best cost over all left pixels reached within
// left_right_max_diff), then cv::filterSpeckles, then no row run of valid
// pixels narrower than the window.
DisparityImage directMatch(const cv::Mat& left, const cv::Mat& right, const MatcherParams& p) {
  cv::Mat l, r, clipped;
  prefilter(left, p.prefilter, p.prefilter_size, p.prefilter_cap, l);
  prefilter(right, p.prefilter, p.prefilter_size, p.prefilter_cap, r);
  clippedMask(left, p.black_level, p.saturation_level, clipped);
  const int width = left.cols, height = left.rows, half = p.window_size / 2;
  const int count = p.num_disparities, cap = p.prefilter_cap, min_d = p.min_disparity;
  const int16_t invalid = static_cast<int16_t>(16 * (min_d - 1));
  const int max_clipped =
      static_cast<int>(std::floor(p.max_clipped_fraction * p.window_size * p.window_size));
  const int texture_threshold = std::max(1, static_cast<int>(std::ceil(p.texture_threshold)));
  const int64_t q16 = std::lround(p.uniqueness_ratio / 100.0 * 65536.0);
  // k = 0 .. count - 1 is disparity min_d + count - 1 - k.
  auto disparityOf = [&](int k) { return min_d + count - 1 - k; };
  const int full_begin = std::max(half, min_d + count - 1 + half);
  const int full_end = std::min(width - half, width - half + min_d);
  const int match_begin =
      p.border_search
          ? std::min(full_begin, std::max(half, min_d + half - 1 + p.min_border_disparities))
          : full_begin;

  cv::Mat disparity16(height, width, CV_16SC1, cv::Scalar(invalid));
  DisparityImage out;
  out.confidence = cv::Mat(height, width, CV_32FC1, cv::Scalar(0.0f));
  std::vector<int> costs(static_cast<size_t>(width) * count);  // one row: costs[x * count + k]
  for (int y = half; y < height - half; ++y) {
    for (int x = half; x < width - half; ++x) {
      int energy = 0, clipped_count = 0;
      for (int dy = -half; dy <= half; ++dy) {
        for (int dx = -half; dx <= half; ++dx) {
          energy += std::abs(l.at<uint8_t>(y + dy, x + dx) - cap);
          clipped_count += clipped.at<uint8_t>(y + dy, x + dx);
        }
      }
      out.confidence.at<float>(y, x) = static_cast<float>(clipped_count > max_clipped ? 0 : energy);
      for (int k = 0; k < count; ++k) {
        int sad = 0;
        for (int dy = -half; dy <= half; ++dy) {
          for (int dx = -half; dx <= half; ++dx) {
            const int xr = x + dx - disparityOf(k);
            const int rv = xr >= 0 && xr < width ? r.at<uint8_t>(y + dy, xr) : cap;
            sad += std::abs(l.at<uint8_t>(y + dy, x + dx) - rv);
          }
        }
        costs[static_cast<size_t>(x) * count + k] = sad;
      }
    }
    std::vector<int> best_ks(width, 0);
    int16_t* row = disparity16.ptr<int16_t>(y);
    for (int x = match_begin; x < full_end; ++x) {
      if (out.confidence.at<float>(y, x) < texture_threshold) continue;
      std::vector<int> c(costs.begin() + static_cast<long>(x) * count,
                         costs.begin() + static_cast<long>(x + 1) * count);
      const int first_k = x < full_begin ? min_d + count - 1 - x + half : 0;
      for (int k = 0; k < first_k; ++k) c[k] = 32767;  // windows beyond the right image
      const int best_k = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
      const int best = c[best_k];
      if (x < full_begin && best_k == first_k) continue;
      if (q16 > 0) {
        const int threshold = static_cast<int>(std::min<int64_t>(best + best * q16 / 65536, 32766));
        bool unique = true;
        for (int k = 0; k < count; ++k) {
          if (std::abs(k - best_k) > 1 && c[k] <= threshold) unique = false;
        }
        if (!unique) continue;
      }
      int value = 16 * disparityOf(best_k);
      if (p.subpixel && best_k > 0 && best_k < count - 1) {
        const int larger = c[best_k - 1], smaller = c[best_k + 1];
        const int denominator = 2 * (std::max(larger, smaller) - best);
        if (denominator > 0) {
          const int numerator = 16 * (smaller - larger);
          value += (numerator >= 0 ? numerator + denominator / 2 : numerator - denominator / 2) /
                   denominator;
        }
      }
      row[x] = static_cast<int16_t>(value);
      best_ks[x] = best_k;
    }
    if (!p.left_right_check) continue;
    for (int x = match_begin; x < full_end; ++x) {
      if (row[x] == invalid) continue;
      // Left pixel x at index k sees the right pixel x + k - (min_d + count - 1);
      // so does x' at k' = x + k - x'.
      const int k = best_ks[x];
      int right_best = std::numeric_limits<int>::max();
      for (int xo = half; xo < width - half; ++xo) {
        const int ko = x + k - xo;
        if (ko >= 0 && ko < count) {
          right_best = std::min(right_best, costs[static_cast<size_t>(xo) * count + ko]);
        }
      }
      bool consistent = false;
      for (int j = -p.left_right_max_diff; j <= p.left_right_max_diff; ++j) {
        const int xj = x + j, kj = k - j;
        if (xj >= half && xj < width - half && kj >= 0 && kj < count &&
            costs[static_cast<size_t>(xj) * count + kj] <= right_best) {
          consistent = true;
        }
      }
      if (!consistent) row[x] = invalid;
    }
  }
  if (p.speckle_size > 0) {
    cv::filterSpeckles(disparity16, invalid, p.speckle_size,
                       static_cast<int>(std::lround(16.0 * p.speckle_range)));
  }
  if (p.drop_narrow_runs) {
    // A pixel keeps its match when the valid pixels around it on its row, it
    // included, span at least the window.
    const cv::Mat valid = disparity16 != invalid;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        if (!valid.at<uint8_t>(y, x)) continue;
        int begin = x, end = x + 1;
        while (begin > 0 && valid.at<uint8_t>(y, begin - 1)) --begin;
        while (end < width && valid.at<uint8_t>(y, end)) ++end;
        if (end - begin < p.window_size) disparity16.at<int16_t>(y, x) = invalid;
      }
    }
  }
  out.disparity = cv::Mat(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int16_t d = disparity16.at<int16_t>(y, x);
      out.disparity.at<float>(y, x) =
          d == invalid ? std::numeric_limits<float>::quiet_NaN() : d / 16.0f;
    }
  }
  return out;
}

TEST(SadKernel, EveryPathEqualsTheDirectImplementationOfTheRules) {
  cv::RNG rng(20261216);
  int compared = 0;
  long valid = 0;
  std::vector<SadKernel> kernels = simdKernels();
  kernels.push_back(SadKernel::kPortable);
  for (int trial = 0; trial < 60; ++trial) {
    // Small random scenes (the direct SAD is slow), as in the test above.
    const int width = rng.uniform(72, 120);
    const int height = rng.uniform(24, 40);
    const auto [left, right] = randomPair(rng, width, height, 12, false);

    MatcherParams params;
    params.window_size = 5 + 2 * rng.uniform(0, 4);  // 5..11
    // 16..80: one register, several, and more than one 64-bit mask word.
    params.num_disparities = 16 * rng.uniform(1, 6);
    params.min_disparity = rng.uniform(-12, 12);
    params.texture_threshold = rng.uniform(0, 100);
    const int uniqueness = rng.uniform(0, 4);
    params.uniqueness_ratio = uniqueness == 0   ? 0.0
                              : uniqueness == 1 ? 100.0
                                                : rng.uniform(1.0, 40.0);
    params.left_right_check = rng.uniform(0, 3) != 0;
    params.left_right_max_diff = rng.uniform(0, 3);
    params.subpixel = rng.uniform(0, 4) != 0;
    params.border_search = rng.uniform(0, 3) != 0;
    params.min_border_disparities = std::min(params.num_disparities, rng.uniform(2, 24));
    params.speckle_size = rng.uniform(0, 2) == 0 ? 0 : 20;
    params.speckle_range = rng.uniform(0, 3) * 0.5;
    params.drop_narrow_runs = rng.uniform(0, 2) == 1;
    params.max_clipped_fraction = rng.uniform(0.0, 1.0);
    params.threads = 1;
    if (width < params.window_size + params.num_disparities) continue;
    ASSERT_EQ(params.validate(), "");
    const DisparityImage direct = directMatch(left, right, params);
    for (SadKernel kernel : kernels) {
      params.sad_kernel = kernel;
      const DisparityImage result = BlockMatcher(params).compute(left, right);
      EXPECT_EQ(differingPixels(direct, result), 0)
          << sadKernelName(kernel) << ", trial " << trial << ": " << width << "x" << height
          << ", window " << params.window_size << ", disparities " << params.min_disparity << "+"
          << params.num_disparities << ", uniqueness " << params.uniqueness_ratio;
    }
    valid += cv::countNonZero(direct.disparity == direct.disparity);
    ++compared;
  }
  EXPECT_GT(compared, 30);
  EXPECT_GT(valid, 3000);
}

}  // namespace
}  // namespace hdr_stereo::stereo
