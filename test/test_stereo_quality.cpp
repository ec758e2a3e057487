// The matcher against OpenCV StereoBM on the six Middlebury scenes: with the same
// window (15) and disparity range (64) as stereo_image_proc's defaults, the
// matcher's rules without the narrow-run filter must reach StereoBM's valid
// fraction at no higher bad-2 rate, scene by scene; the filter (on by
// default) trades coverage for errors: what it drops is wrong more often than
// what it keeps, so bad-2 falls on every scene.
// (tools/stereo_quality prints the comparison as a table.)
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>

#include <sys/wait.h>

#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_quality.h"

namespace hdr_stereo {
namespace stereo {
namespace {

class MiddleburyQuality : public testing::TestWithParam<std::string> {};

// One Middlebury scene: views 1 and 5 and view 1's true disparity.
struct Scene {
  std::string dir;
  cv::Mat left, right, truth;
};

Scene loadScene(const std::string& name) {
  Scene scene;
  scene.dir = std::string(HDR_STEREO_DATA_DIR) + "/middlebury/" + name + "/";
  scene.left = cv::imread(scene.dir + "view1.png", cv::IMREAD_GRAYSCALE);
  scene.right = cv::imread(scene.dir + "view5.png", cv::IMREAD_GRAYSCALE);
  if (!scene.left.empty() && !scene.right.empty()) {
    scene.truth = readMiddleburyTruth(scene.dir + "disp1.png");
  }
  return scene;
}

TEST_P(MiddleburyQuality, ValidAtLeastStereoBmAtNoHigherBad2) {
  const Scene scene = loadScene(GetParam());
  ASSERT_FALSE(scene.left.empty() || scene.right.empty()) << "missing " << scene.dir;
  const cv::Mat& left = scene.left;
  const cv::Mat& right = scene.right;
  const cv::Mat& truth = scene.truth;

  MatcherParams ours;  // defaults: window 15, disparities 0..63
  ours.drop_narrow_runs = false;
  MatcherParams bm;  // stereo_image_proc's StereoBM settings
  bm.speckle_range = 4.0 / 16.0;
  const DisparityQuality q_ours =
      evaluateDisparity(BlockMatcher(ours).compute(left, right).disparity, truth);
  const DisparityQuality q_bm = evaluateDisparity(stereoBmDisparity(left, right, bm), truth);
  // Sanity: the comparison is about real matching, not an empty image.
  EXPECT_GT(q_bm.valid_fraction(), 0.3);
  EXPECT_GE(q_ours.valid_fraction(), q_bm.valid_fraction());
  EXPECT_LE(q_ours.bad_rate(), q_bm.bad_rate());
}

TEST_P(MiddleburyQuality, NarrowRunFilterDropsMoreWrongThanItKeeps) {
  const Scene scene = loadScene(GetParam());
  ASSERT_FALSE(scene.left.empty() || scene.right.empty()) << "missing " << scene.dir;
  const cv::Mat& left = scene.left;
  const cv::Mat& right = scene.right;
  const cv::Mat& truth = scene.truth;

  MatcherParams without;
  without.drop_narrow_runs = false;
  const cv::Mat all = BlockMatcher(without).compute(left, right).disparity;
  const cv::Mat kept = BlockMatcher(MatcherParams()).compute(left, right).disparity;
  cv::Mat dropped = all.clone();
  dropped.setTo(std::numeric_limits<float>::quiet_NaN(), kept == kept);
  const DisparityQuality q_all = evaluateDisparity(all, truth);
  const DisparityQuality q_kept = evaluateDisparity(kept, truth);
  const DisparityQuality q_dropped = evaluateDisparity(dropped, truth);
  ASSERT_GT(q_dropped.valid_known, 0);
  EXPECT_EQ(q_kept.valid + q_dropped.valid, q_all.valid);
  EXPECT_GT(q_dropped.bad_rate(), q_kept.bad_rate());
  EXPECT_LT(q_kept.bad_rate(), q_all.bad_rate());
}

INSTANTIATE_TEST_SUITE_P(SixScenes, MiddleburyQuality,
                         testing::Values("Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"));

TEST(DisparityQuality, CountsValidKnownAndBadPixels) {
  cv::Mat disparity = (cv::Mat_<float>(1, 4) << 10.0f, 13.0f, std::nanf(""), 7.0f);
  cv::Mat truth = (cv::Mat_<float>(1, 4) << 11.0f, 10.0f, 5.0f, 0.0f);
  const DisparityQuality q = evaluateDisparity(disparity, truth);
  EXPECT_EQ(q.total, 4);
  EXPECT_EQ(q.valid, 3);
  EXPECT_EQ(q.valid_known, 2);
  EXPECT_EQ(q.bad, 1);
  EXPECT_DOUBLE_EQ(q.bad_rate(), 0.5);
}

}  // namespace
}  // namespace stereo
// tools/stereo_quality: --help prints the usage; a bad value or a missing
// scene file is refused (exit 2, naming it) before any matching starts.
std::pair<int, std::string> runTool(const std::string& args) {
  FILE* pipe =
      ::popen((std::string(HDR_STEREO_STEREO_QUALITY) + " " + args + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[512];
  while (pipe && std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pipe ? ::pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

TEST(StereoQualityTool, ChecksItsWholeCommandLineBeforeItStarts) {
  auto [status, output] = runTool("--help");
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("usage: stereo_quality"), std::string::npos) << output;
  for (const char* bad : {"--window 4", "--disparities 50", "--bogus", "/nonexistent",
                          "--data /nonexistent", "a 15 x"}) {
    std::tie(status, output) = runTool(bad);
    EXPECT_EQ(status, 2) << bad << ": " << output;
    EXPECT_EQ(output.find("scene    |"), std::string::npos) << bad << ": the run started";
  }
  std::tie(status, output) = runTool("--window 4");
  EXPECT_NE(output.find("window_size = 4"), std::string::npos) << output;
  std::tie(status, output) = runTool("/nonexistent");
  EXPECT_NE(output.find("missing /nonexistent/middlebury/Aloe/view1.png"), std::string::npos)
      << output;
}

}  // namespace hdr_stereo
