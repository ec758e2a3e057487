// bracket_eval end to end on a small scene (a crop of Middlebury Art, both
// views and both truths cut at the same columns so the disparities hold):
// its JSON has one object per method with valid, bad2 and coverage in range,
// and each method's bad-2 beside the best single exposure's on the pixels both
// match and at equal valid count; it refuses a bad parameter by name.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <string>

#include "child_process.h"

namespace {

const std::string kArt = std::string(HDR_STEREO_DATA_DIR) + "/middlebury/Art";

// Runs `command`, returns its stdout; `status` gets the exit status.
std::string run(const std::string& command, int* status) {
  auto [exit_status, output] = hdr_stereo::test::runStdout(command);
  *status = exit_status;
  return output;
}

std::string smallScene() {
  char pattern[] = "/tmp/test_bracket_eval_XXXXXX";
  const std::string folder = mkdtemp(pattern);
  const cv::Rect crop(120, 90, 240, 180);
  for (const char* name : {"view1.png", "view5.png", "disp1.png", "disp5.png"}) {
    const cv::Mat image = cv::imread(kArt + "/" + name, cv::IMREAD_UNCHANGED);
    if (image.empty()) return "";
    cv::imwrite(folder + "/" + name, image(crop));
  }
  return folder;
}

TEST(BracketEval, JsonHoldsEveryMethodInRange) {
  const std::string folder = smallScene();
  ASSERT_FALSE(folder.empty()) << "cannot read " << kArt;
  int status = -1;
  const std::string out =
      run(std::string(HDR_STEREO_BRACKET_EVAL) + " " + folder + " --json 2>/dev/null", &status);
  std::system(("rm -rf '" + folder + "'").c_str());
  ASSERT_EQ(status, 0) << out;
  // One line, one object.
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.find('\n'), out.size() - 1) << out;
  const std::string number = "([0-9.eE+-]+)";
  double coverage[5] = {};
  int m = 0;
  for (const char* method : {"single", "auto", "mertens", "bracket", "adaptive"}) {
    const std::regex entry("\"" + std::string(method) + "\": \\{\"valid\": " + number +
                           ", \"bad2\": " + number + ", \"coverage\": " + number +
                           ", \"common\": " + number + ", \"bad2_common\": " + number +
                           ", \"single_bad2_common\": " + number + ", \"equal_valid\": " + number +
                           ", \"bad2_equal\": " + number + ", \"single_bad2_equal\": " + number);
    std::smatch match;
    ASSERT_TRUE(std::regex_search(out, match, entry)) << method << " missing in " << out;
    const double valid = std::stod(match[1]), bad2 = std::stod(match[2]);
    coverage[m] = std::stod(match[3]);
    EXPECT_GE(valid, 0.0) << method;
    EXPECT_LE(valid, 1.0) << method;
    EXPECT_GE(bad2, 0.0) << method;
    EXPECT_LE(bad2, 1.0) << method;
    EXPECT_GE(coverage[m], 0.0) << method;
    // Good pixels are valid pixels: coverage of the known ones cannot exceed 1.
    EXPECT_LE(coverage[m], 1.0) << method;
    const double common = std::stod(match[4]), bad2_common = std::stod(match[5]),
                 single_bad2_common = std::stod(match[6]), equal = std::stod(match[7]),
                 bad2_equal = std::stod(match[8]), single_bad2_equal = std::stod(match[9]);
    // The pixels both match are at most as many as the one with fewer has.
    EXPECT_GE(common, 0.0) << method;
    EXPECT_LE(common, equal) << method;
    EXPECT_LE(equal, 1.0) << method;
    for (double rate : {bad2_common, single_bad2_common, bad2_equal, single_bad2_equal}) {
      EXPECT_GE(rate, 0.0) << method;
      EXPECT_LE(rate, 1.0) << method;
    }
    if (m == 0) {  // the single exposure beside itself: the same pixels, the same rate
      EXPECT_EQ(bad2_common, bad2) << out;
      EXPECT_EQ(single_bad2_common, bad2) << out;
      EXPECT_EQ(bad2_equal, bad2) << out;
    }
    ++m;
  }
  // The scene at 1000:1 is matchable at all: the best exposure finds some of it.
  EXPECT_GT(coverage[0], 0.05) << out;
}

TEST(BracketEval, RefusesABadContrastByName) {
  int status = -1;
  const std::string out =
      run(std::string(HDR_STEREO_BRACKET_EVAL) + " " + kArt + " --contrast 0 2>&1", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--contrast"), std::string::npos) << out;
}

}  // namespace
