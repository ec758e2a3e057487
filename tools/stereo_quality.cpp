// stereo_quality: the matcher against OpenCV StereoBM on the six Middlebury
// scenes (../shared/data/middlebury, single exposure), same window and disparity
// range (stereo_image_proc's defaults: 15 and 64) and StereoBM otherwise at
// stereo_image_proc's defaults. Prints valid fraction and bad-2 rate per scene:
// of our matcher's rules without the narrow-run filter ("ours", judged against
// StereoBM) and of its defaults (the filter on: "default").
//   build/devel/lib/hdr_stereo/stereo_quality [--data DIR] [--window N] [--disparities N]
// (or the three positionally, as before: [data_dir] [window] [disparities]).
// The whole command line and the six scenes' files are checked before any
// matching; --help prints the usage. Its last line is one JSON object {scene: {ours: {valid, bad2},
// default: {valid, bad2}, stereo_bm: {valid, bad2}}, all: ...}. Exit status 0 when ours reaches
// StereoBM's valid fraction at no higher bad-2 on every scene, 1 otherwise, 2 on missing data.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_quality.h"

#ifndef HDR_STEREO_DATA_DIR
#define HDR_STEREO_DATA_DIR "../shared/data"
#endif

namespace {
void accumulate(hdr_stereo::stereo::DisparityQuality& sum,
                const hdr_stereo::stereo::DisparityQuality& scene) {
  sum.total += scene.total;
  sum.valid += scene.valid;
  sum.valid_known += scene.valid_known;
  sum.bad += scene.bad;
}

hdr_stereo::eval::JsonObject json(const hdr_stereo::stereo::DisparityQuality& ours,
                                  const hdr_stereo::stereo::DisparityQuality& filtered,
                                  const hdr_stereo::stereo::DisparityQuality& bm) {
  using hdr_stereo::eval::JsonObject;
  return JsonObject()
      .add("ours",
           JsonObject().add("valid", ours.valid_fraction(), 5).add("bad2", ours.bad_rate(), 5))
      .add("default", JsonObject()
                          .add("valid", filtered.valid_fraction(), 5)
                          .add("bad2", filtered.bad_rate(), 5))
      .add("stereo_bm",
           JsonObject().add("valid", bm.valid_fraction(), 5).add("bad2", bm.bad_rate(), 5));
}

const char* const kScenes[] = {"Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"};

const char* const kUsage =
    "usage: stereo_quality [--data DIR] [--window N] [--disparities N]\n"
    "       stereo_quality [data_dir] [window] [disparities]\n"
    "  DIR holds middlebury/<scene>/view1.png, view5.png, disp1.png (default " HDR_STEREO_DATA_DIR
    ")\n"
    "  --window: correlation window, odd, as stereo_image_proc's (default 15)\n"
    "  --disparities: disparity range, a multiple of 16 (default 64)\n";
}  // namespace

int main(int argc, char** argv) {
  using namespace hdr_stereo::stereo;
  std::string data = HDR_STEREO_DATA_DIR;
  MatcherParams ours;  // our defaults for everything but window and range
  ours.window_size = 15;
  ours.num_disparities = 64;
  std::vector<std::string> positional;
  hdr_stereo::eval::CommandLine cli("stereo_quality", kUsage);
  cli.option("--data", &data)
      .option("--window", &ours.window_size)
      .option("--disparities", &ours.num_disparities)
      .positional(&positional);
  try {
    if (!cli.parse(argc, argv)) return 0;
    if (positional.size() > 3) {
      throw std::invalid_argument("at most three arguments (data_dir window disparities), got " +
                                  std::to_string(positional.size()));
    }
    const auto number = [](const std::string& name, const std::string& text) {
      std::size_t used = 0;
      int value = 0;
      try {
        value = std::stoi(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text.empty()) {
        throw std::invalid_argument(name + " = '" + text + "' is not a whole number");
      }
      return value;
    };
    if (positional.size() > 0) data = positional[0];
    if (positional.size() > 1) ours.window_size = number("window", positional[1]);
    if (positional.size() > 2) ours.num_disparities = number("disparities", positional[2]);
    const std::string error = ours.validate();
    if (!error.empty()) throw std::invalid_argument(error);
    for (const char* scene : kScenes) {
      for (const char* file : {"view1.png", "view5.png", "disp1.png"}) {
        const std::string path = data + "/middlebury/" + scene + "/" + file;
        if (!std::ifstream(path)) throw std::invalid_argument("missing " + path + " (--data)");
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "stereo_quality: %s\n%s", e.what(), kUsage);
    return 2;
  }
  // StereoBM as stereo_image_proc configures it (Disparity.cfg defaults; its
  // speckle_range 4 is in StereoBM's 1/16 pixels).
  MatcherParams bm;
  bm.window_size = ours.window_size;
  bm.num_disparities = ours.num_disparities;
  bm.prefilter = Prefilter::kXSobel;
  bm.prefilter_size = 9;
  bm.prefilter_cap = 31;
  bm.texture_threshold = 10;
  bm.uniqueness_ratio = 15;
  bm.speckle_size = 100;
  bm.speckle_range = 4.0 / 16.0;

  MatcherParams filtered = ours;  // the defaults, narrow runs dropped
  ours.drop_narrow_runs = false;
  BlockMatcher matcher(ours);
  BlockMatcher default_matcher(filtered);
  std::printf("window %d, disparities %d..%d; bad-2: valid pixels > 2 px from known truth\n",
              ours.window_size, ours.min_disparity, ours.maxDisparity());
  std::printf("%-8s | %12s %10s | %12s %10s | %13s %12s | %s\n", "scene", "ours valid", "ours bad2",
              "bm valid", "bm bad2", "default valid", "default bad2",
              "ours >= bm valid, <= bm bad-2");
  bool all_pass = true;
  DisparityQuality sum_ours, sum_bm, sum_filtered;
  hdr_stereo::eval::JsonObject scenes_json;
  for (const char* scene : kScenes) {
    const std::string dir = data + "/middlebury/" + scene + "/";
    const cv::Mat left = cv::imread(dir + "view1.png", cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(dir + "view5.png", cv::IMREAD_GRAYSCALE);
    if (left.empty() || right.empty()) {
      std::fprintf(stderr, "missing %sview1.png / view5.png\n", dir.c_str());
      return 2;
    }
    const cv::Mat truth = readMiddleburyTruth(dir + "disp1.png");
    const DisparityQuality q_ours =
        evaluateDisparity(matcher.compute(left, right).disparity, truth);
    const DisparityQuality q_bm = evaluateDisparity(stereoBmDisparity(left, right, bm), truth);
    const DisparityQuality q_filtered =
        evaluateDisparity(default_matcher.compute(left, right).disparity, truth);
    const bool pass =
        q_ours.valid_fraction() >= q_bm.valid_fraction() && q_ours.bad_rate() <= q_bm.bad_rate();
    all_pass = all_pass && pass;
    std::printf("%-8s | %11.2f%% %9.2f%% | %11.2f%% %9.2f%% | %12.2f%% %11.2f%% | %s\n", scene,
                100 * q_ours.valid_fraction(), 100 * q_ours.bad_rate(), 100 * q_bm.valid_fraction(),
                100 * q_bm.bad_rate(), 100 * q_filtered.valid_fraction(),
                100 * q_filtered.bad_rate(), pass ? "yes" : "NO");
    scenes_json.add(scene, json(q_ours, q_filtered, q_bm));
    accumulate(sum_filtered, q_filtered);
    accumulate(sum_ours, q_ours);
    accumulate(sum_bm, q_bm);
  }
  std::printf("%-8s | %11.2f%% %9.2f%% | %11.2f%% %9.2f%% | %12.2f%% %11.2f%% | %s\n", "all",
              100 * sum_ours.valid_fraction(), 100 * sum_ours.bad_rate(),
              100 * sum_bm.valid_fraction(), 100 * sum_bm.bad_rate(),
              100 * sum_filtered.valid_fraction(), 100 * sum_filtered.bad_rate(),
              all_pass ? "yes on every scene" : "NOT on every scene");
  std::printf("%s\n", scenes_json.add("all", json(sum_ours, sum_filtered, sum_bm)).str().c_str());
  return all_pass ? 0 : 1;
}
