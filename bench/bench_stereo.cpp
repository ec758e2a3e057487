// Matcher speed: hdr_stereo's block matcher (with confidence) against OpenCV's
// StereoBM on the same pairs (the six Middlebury scenes, resized), same window
// (11) and disparities, other settings as stereo_image_proc's defaults, at two
// sizes: the reference rig's 640x480 with 64 disparities, and a Bumblebee XB3's
// 1280x960 with 128 (twice the focal length in pixels, so twice the
// disparities for the same depths). Names differ only in hdr_stereo /
// opencv_stereobm. On a shared machine, pin and prioritise the run (root):
// chrt -f 10 taskset -c 1 ...
//   build/devel/lib/hdr_stereo/bench_stereo --benchmark_repetitions=10
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
//   build/devel/lib/hdr_stereo/bench_stereo --benchmark_filter="1280x960.*threads:1"
#include <benchmark/benchmark.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "hdr_stereo/stereo/block_matcher.h"

#ifndef HDR_STEREO_DATA_DIR
#define HDR_STEREO_DATA_DIR "../shared/data"
#endif

namespace {

using Pair = std::pair<cv::Mat, cv::Mat>;

// The pairs at one size, loaded and resized once per size.
std::vector<Pair> loadPairs(const cv::Size& size) {
  std::vector<Pair> result;
  for (const char* scene : {"Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"}) {
    const std::string dir = std::string(HDR_STEREO_DATA_DIR) + "/middlebury/" + scene + "/";
    cv::Mat left = cv::imread(dir + "view1.png", cv::IMREAD_GRAYSCALE);
    cv::Mat right = cv::imread(dir + "view5.png", cv::IMREAD_GRAYSCALE);
    if (left.empty() || right.empty()) continue;
    cv::resize(left, left, size, 0, 0, cv::INTER_LINEAR);
    cv::resize(right, right, size, 0, 0, cv::INTER_LINEAR);
    result.emplace_back(left, right);
  }
  return result;
}

// One benchmarked size: the image and the disparities searched at it.
struct Case {
  int width, height, disparities;
};
constexpr Case kReference{640, 480, 64};
constexpr Case kXb3{1280, 960, 128};

const std::vector<Pair>& pairs(const Case& c) {
  // Each loaded on first use: a run of one size does not wait for the other.
  if (c.width == kXb3.width) {
    static const std::vector<Pair> xb3 = loadPairs(cv::Size(kXb3.width, kXb3.height));
    return xb3;
  }
  static const std::vector<Pair> reference =
      loadPairs(cv::Size(kReference.width, kReference.height));
  return reference;
}

constexpr int kWindow = 11;

void hdrStereo(benchmark::State& state, Case c, int threads, bool checks) {
  cv::setNumThreads(threads);
  hdr_stereo::stereo::MatcherParams params;
  params.window_size = kWindow;
  params.num_disparities = c.disparities;
  params.speckle_size = 100;
  params.speckle_range = 4.0 / 16.0;  // stereo_image_proc's 4, in StereoBM's 1/16 pixels
  params.threads = threads;
  params.left_right_check = checks;
  params.border_search = checks;
  hdr_stereo::stereo::BlockMatcher matcher(params);
  hdr_stereo::stereo::DisparityImage result;
  const auto& input = pairs(c);
  if (input.empty()) {
    state.SkipWithError("Middlebury pairs not found under " HDR_STEREO_DATA_DIR);
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    const Pair& pair = input[i++ % input.size()];
    matcher.compute(pair.first, pair.second, result);
    benchmark::DoNotOptimize(result.disparity.data);
  }
  state.SetItemsProcessed(state.iterations());
}

void openCvStereoBm(benchmark::State& state, Case c, int threads, bool /*checks: ours only*/) {
  cv::setNumThreads(threads);
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(c.disparities, kWindow);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_XSOBEL);
  bm->setPreFilterSize(9);
  bm->setPreFilterCap(31);
  bm->setMinDisparity(0);
  bm->setTextureThreshold(10);
  bm->setUniquenessRatio(15);
  bm->setSpeckleWindowSize(100);
  bm->setSpeckleRange(4);
  cv::Mat disparity16;
  const auto& input = pairs(c);
  if (input.empty()) {
    state.SkipWithError("Middlebury pairs not found under " HDR_STEREO_DATA_DIR);
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    const Pair& pair = input[i++ % input.size()];
    bm->compute(pair.first, pair.second, disparity16);
    benchmark::DoNotOptimize(disparity16.data);
  }
  state.SetItemsProcessed(state.iterations());
}

// On a shared machine the fastest repetition is the least disturbed one.
double minimum(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}

const int registered = [] {
  // checks: our default validity (left-right check and border search, the
  // settings of the quality table) or neither; StereoBM has neither option, so
  // its two runs are the same matcher, named to pair with ours.
  for (const Case& c : {kReference, kXb3}) {
    for (bool checks : {true, false}) {
      for (int threads : {1, 2}) {
        const std::string suffix = "/" + std::to_string(c.width) + "x" + std::to_string(c.height) +
                                   "/window11/disparities" + std::to_string(c.disparities) +
                                   "/checks:" + std::string(checks ? "lr_border" : "none") +
                                   "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(("BM_match/hdr_stereo" + suffix).c_str(), hdrStereo, c,
                                     threads, checks)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->ComputeStatistics("min", minimum);
        benchmark::RegisterBenchmark(("BM_match/opencv_stereobm" + suffix).c_str(), openCvStereoBm,
                                     c, threads, checks)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->ComputeStatistics("min", minimum);
      }
    }
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
