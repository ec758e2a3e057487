// bracket_eval: the HDR routes compared on real texture and geometry. A
// Middlebury-layout folder (view1, view5, disp1, disp5) is relit by the
// image-based scene (sim/image_scene.h) at a lamp-lit : shadowed contrast and
// exposed through the simulated camera preset's sensor and lens; then
//   single:   the best single exposure, an oracle over a sweep of settings
//             (best good coverage, which only ground truth can tell);
//   auto:     the grey-world controller (the package's auto exposure) run to
//             convergence, one frame at its setting;
//   mertens:  Mertens exposure fusion (cv::createMergeMertens) of each eye's
//             full-range bracket, then one match;
//   bracket:  the full-range bracket, each exposure matched, merged by
//             confidence (stereo::mergeByConfidence, the merge of stereo_node);
//   adaptive: the coverage prober's nE settings (exposure/coverage_prober.h)
//             from one probe over the full range, matched and merged alike.
// Each gives the valid fraction, the bad-2 rate (valid pixels with known truth
// more than 2 px off) and the good coverage (known pixels within 2 px). A
// method that matches more pixels than another adds the hard ones (the
// shadowed half the best single exposure never matches), so bad-2 alone
// compares different pixels; beside it, each method against the best single
// exposure on the same footing:
//   common: bad-2 of both on the pixels both match (valid, truth known);
//   equal:  bad-2 of both at equal valid count, the one with more valid known
//           pixels keeping only its most confident ones, as many as the other has.
// usage: kUsage below (bracket_eval --help).
// Prints the settings it used and a table per folder; its last line is one
// JSON object {single, auto, mertens, bracket, adaptive: {valid, bad2,
// coverage, common, bad2_common, single_bad2_common, equal_valid, bad2_equal,
// single_bad2_equal, settings}} (common and equal_valid: the shares of the
// known pixels the two comparisons rest on) (with several folders, these hold the geometric mean
// over the folders, the paired rates pooled over their pixels, null where no
// pixel is shared, and "scenes" holds each one). --json prints that line only.
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/grey_world_controller.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/exposure/scheduler_ranges.h"
#include "hdr_stereo/sim/image_scene.h"
#include "hdr_stereo/sim/lens_glare.h"
#include "hdr_stereo/sim/sensor_model.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::eval {
namespace {

const char kUsage[] =
    "usage: bracket_eval FOLDER... [--contrast R] [--camera realistic|ideal] [--json]\n"
    "                    [--sweep N] [--n-exposures N] [--window W]";

struct Options {
  std::vector<std::string> folders;
  double contrast = 1000.0;
  std::string camera = "realistic";
  bool json_only = false;
  int sweep = 21;        // settings of the single-exposure oracle's sweep
  int n_exposures = 5;   // nE of the bracket, Mertens and adaptive
  int window = 15;       // matcher window (stereo_image_proc's default)
  int auto_frames = 60;  // the grey-world loop's limit; it converges well before
};

const std::vector<std::string> kMethods = {"single", "auto", "mertens", "bracket", "adaptive"};
constexpr double kBadThresholdPx = 2.0;  // bad-2: further than this from the truth

// A method against the best single exposure on the same pixels, as pixel
// counts (so that several scenes pool: rates over their summed pixels).
struct PairedBad2 {
  double known = 0;                                       // pixels of known truth
  double both = 0, bad = 0, single_bad = 0;               // both match; of those bad-2 in each
  double equal = 0, bad_equal = 0, single_bad_equal = 0;  // at equal count
  static double rate(double part, double whole) {
    return whole > 0 ? part / whole : std::numeric_limits<double>::quiet_NaN();
  }
  double common() const { return rate(both, known); }
  double bad2Common() const { return rate(bad, both); }
  double singleBad2Common() const { return rate(single_bad, both); }
  double equalValid() const { return rate(equal, known); }
  double bad2Equal() const { return rate(bad_equal, equal); }
  double singleBad2Equal() const { return rate(single_bad_equal, equal); }
  PairedBad2& operator+=(const PairedBad2& o) {
    known += o.known, both += o.both, bad += o.bad, single_bad += o.single_bad;
    equal += o.equal, bad_equal += o.bad_equal, single_bad_equal += o.single_bad_equal;
    return *this;
  }
};

struct Quality {
  double valid = 0.0, bad2 = 0.0, coverage = 0.0;
  std::vector<double> settings;  // the exposure settings the method used
  stereo::DisparityImage image;  // the method's disparity and confidence
  PairedBad2 paired;             // against the best single exposure
};

// Valid pixels of known truth: their confidence and whether they are bad-2.
struct KnownMatch {
  float confidence;
  bool bad;
};
std::vector<KnownMatch> knownMatches(const stereo::DisparityImage& image, const cv::Mat1f& truth) {
  std::vector<KnownMatch> matches;
  for (int y = 0; y < truth.rows; ++y) {
    for (int x = 0; x < truth.cols; ++x) {
      const float d = image.disparity.at<float>(y, x), t = truth(y, x);
      if (std::isnan(d) || !(t > 0.0f)) continue;
      matches.push_back({image.confidence.at<float>(y, x), std::abs(d - t) > kBadThresholdPx});
    }
  }
  return matches;
}

// Bad-2 pixels among the `count` most confident of `matches`.
double badOfMostConfident(std::vector<KnownMatch> matches, size_t count) {
  if (count == 0) return 0.0;
  std::nth_element(
      matches.begin(), matches.begin() + (count - 1), matches.end(),
      [](const KnownMatch& a, const KnownMatch& b) { return a.confidence > b.confidence; });
  const auto bad = std::count_if(matches.begin(), matches.begin() + count,
                                 [](const KnownMatch& m) { return m.bad; });
  return static_cast<double>(bad);
}

PairedBad2 pairedWithSingle(const Quality& method, const Quality& single, const cv::Mat1f& truth,
                            int known) {
  PairedBad2 paired;
  int both = 0, bad = 0, single_bad = 0;
  for (int y = 0; y < truth.rows; ++y) {
    for (int x = 0; x < truth.cols; ++x) {
      const float t = truth(y, x), d = method.image.disparity.at<float>(y, x),
                  s = single.image.disparity.at<float>(y, x);
      if (!(t > 0.0f) || std::isnan(d) || std::isnan(s)) continue;
      ++both;
      bad += std::abs(d - t) > kBadThresholdPx;
      single_bad += std::abs(s - t) > kBadThresholdPx;
    }
  }
  paired.known = known;
  paired.both = both;
  paired.bad = bad;
  paired.single_bad = single_bad;
  const auto ours = knownMatches(method.image, truth), theirs = knownMatches(single.image, truth);
  const size_t count = std::min(ours.size(), theirs.size());
  paired.equal = static_cast<double>(count);
  paired.bad_equal = badOfMostConfident(ours, count);
  paired.single_bad_equal = badOfMostConfident(theirs, count);
  return paired;
}

// The relit scene through one camera: its sensor (response, fixed pattern,
// noise) and its lens glare, as SimStereoCamera applies them to rendered scenes.
class RelitPair {
 public:
  RelitPair(const std::string& folder, const Options& options)
      : scene_(sim::ImageScene::load(folder, sceneOptions(options))),
        camera_(cameraOptions(options)),
        sensor_(camera_.sensor, camera_.seed),
        space_(simRange(camera_), 1.0 / kFrameRateHz) {
    truth_ = scene_.leftDisparity();
    known_ = cv::countNonZero(truth_ > 0.0f);
    if (known_ == 0) throw std::runtime_error(folder + "/disp1.png: no known disparity");
    left_ = scene_.leftLuminance().clone();
    right_ = scene_.rightLuminance().clone();
    // Glare is linear in the light, so the static scene needs it once.
    sim::applyVeilingGlare(camera_.glare, &left_);
    sim::applyVeilingGlare(camera_.glare, &right_);
    left_pattern_ = sensor_.makeFixedPattern(left_.size(), 0, 1.0);
    right_pattern_ = sensor_.makeFixedPattern(right_.size(), 1, camera_.right_gain_ratio);
    // Disparity range wide enough for the scene: its largest true disparity,
    // rounded up to the matcher's multiple of 16.
    double max_disparity = 0.0;
    cv::minMaxLoc(truth_, nullptr, &max_disparity);
    params_.window_size = options.window;
    params_.num_disparities =
        std::clamp(16 * static_cast<int>(std::ceil((max_disparity + 1.0) / 16.0)), 16, 256);
    matcher_ = std::make_unique<stereo::BlockMatcher>(params_);
  }

  const exposure::ExposureSpace& space() const { return space_; }
  const stereo::MatcherParams& params() const { return params_; }
  const sim::SensorParameters& sensor() const { return camera_.sensor; }
  int known() const { return known_; }
  const cv::Mat1f& truth() const { return truth_; }
  cv::Size size() const { return left_.size(); }

  // One frame of both eyes at `setting`, each with its own noise.
  void expose(double setting, cv::Mat1b* left, cv::Mat1b* right) {
    const auto exposure = space_.toExposure(setting);
    sensor_.expose(left_, exposure.shutter_s, exposure.gain_db, 2 * frame_, left,
                   left_pattern_.gain.empty() ? nullptr : &left_pattern_);
    sensor_.expose(right_, exposure.shutter_s, exposure.gain_db, 2 * frame_ + 1, right,
                   right_pattern_.gain.empty() ? nullptr : &right_pattern_);
    ++frame_;
  }
  stereo::DisparityImage match(const cv::Mat& left, const cv::Mat& right) {
    return matcher_->compute(left, right);
  }
  stereo::DisparityImage frameAt(double setting) {
    cv::Mat1b left, right;
    expose(setting, &left, &right);
    return match(left, right);
  }
  Quality quality(const stereo::DisparityImage& image, std::vector<double> settings) const {
    const stereo::DisparityQuality q =
        stereo::evaluateDisparity(image.disparity, truth_, kBadThresholdPx);
    Quality result;
    result.valid = q.valid_fraction();
    result.bad2 = q.bad_rate();
    result.coverage = static_cast<double>(q.valid_known - q.bad) / known_;
    result.settings = std::move(settings);
    result.image = image;
    return result;
  }

 private:
  static constexpr double kFrameRateHz = 25.0;  // the reference camera's

  static sim::ImageSceneOptions sceneOptions(const Options& options) {
    sim::ImageSceneOptions scene;
    scene.contrast_ratio = options.contrast;
    return scene;
  }
  static camera::SimStereoCameraOptions cameraOptions(const Options& options) {
    camera::SimStereoCameraOptions camera;
    camera::applySimCameraPreset(camera::parseSimCameraPreset(options.camera), &camera);
    return camera;
  }
  static camera::ExposureRange simRange(const camera::SimStereoCameraOptions& camera) {
    camera::ExposureRange range = camera.exposure_range;
    // As SimStereoCamera: an unset maximum shutter is one frame period.
    if (range.shutter_max_s <= 0.0) range.shutter_max_s = 1.0 / kFrameRateHz;
    return range;
  }

  sim::ImageScene scene_;
  camera::SimStereoCameraOptions camera_;
  sim::SensorModel sensor_;
  exposure::ExposureSpace space_;
  stereo::MatcherParams params_;
  std::unique_ptr<stereo::BlockMatcher> matcher_;
  cv::Mat1f truth_, left_, right_;
  sim::FixedPattern left_pattern_, right_pattern_;
  int known_ = 0;
  uint64_t frame_ = 0;
};

stereo::DisparityImage mergeAt(RelitPair& pair, const std::vector<double>& settings) {
  std::vector<stereo::DisparityImage> set;
  for (double s : settings) set.push_back(pair.frameAt(s));
  return stereo::mergeByConfidence(set);
}

// Mertens fusion of one eye's exposures to an 8-bit image.
cv::Mat1b fuse(const std::vector<cv::Mat>& exposures) {
  cv::Mat fused;
  cv::createMergeMertens()->process(exposures, fused);
  cv::Mat1b image;
  fused.convertTo(image, CV_8U, 255.0);  // saturating: fusion may overshoot [0, 1]
  return image;
}

std::map<std::string, Quality> evaluate(const std::string& folder, const Options& options,
                                        Progress& progress, std::string* settings_text) {
  RelitPair pair(folder, options);
  std::map<std::string, Quality> results;
  const auto log = [&](const std::string& what) { progress.step(folder + ": " + what); };

  log("sweep of " + std::to_string(options.sweep) + " single exposures");
  Quality best;
  best.coverage = -1.0;
  for (double s : exposure::probeSettings(options.sweep)) {
    const Quality q = pair.quality(pair.frameAt(s), {s});
    if (q.coverage > best.coverage) best = q;
  }
  results["single"] = best;

  log("auto exposure");
  const exposure::SchedulerConfig scheduler;  // the package's defaults
  const exposure::GreyWorldController grey_world(scheduler.auto_target, pair.space().spanDb());
  double setting = scheduler.fixed_setting;  // start mid-range
  cv::Mat1b left, right;
  int auto_frames = 0;
  for (; auto_frames < options.auto_frames; ++auto_frames) {
    pair.expose(setting, &left, &right);
    const double next = grey_world.next(setting, cv::mean(left)[0] / 255.0);
    if (std::abs(next - setting) < 0.05) break;  // converged: less than a twentieth of a step
    setting = next;
  }
  results["auto"] = pair.quality(pair.match(left, right), {setting});

  const std::vector<double> bracket =
      exposure::CyclePattern(exposure::CyclePatternType::kRampUpDown, options.n_exposures)
          .settings({});
  log("Mertens fusion");
  {
    std::vector<cv::Mat> lefts, rights;
    for (double s : bracket) {
      pair.expose(s, &left, &right);
      lefts.push_back(left.clone());
      rights.push_back(right.clone());
    }
    results["mertens"] = pair.quality(pair.match(fuse(lefts), fuse(rights)), bracket);
  }

  log("full-range bracket");
  results["bracket"] = pair.quality(mergeAt(pair, bracket), bracket);

  log("adaptive selection");
  {
    const std::vector<double> probe = exposure::probeSettings(scheduler.probe_settings);
    std::vector<stereo::ValidMask> masks;
    for (double s : probe) masks.push_back(stereo::validMaskOf(pair.frameAt(s)));
    std::vector<exposure::CoverageSample> samples;
    for (size_t i = 0; i < probe.size(); ++i) samples.push_back({probe[i], &masks[i]});
    const auto choice =
        exposure::chooseCoverageSettings(samples, options.n_exposures, scheduler.min_valid_count);
    results["adaptive"] = pair.quality(mergeAt(pair, choice.settings), choice.settings);
  }
  for (const auto& m : kMethods) {
    results[m].paired =
        pairedWithSingle(results[m], results.at("single"), pair.truth(), pair.known());
  }

  std::ostringstream text;
  text << "scene " << folder << ": " << pair.size().width << "x" << pair.size().height << ", "
       << pair.known() << " pixels of known disparity; matcher window " << pair.params().window_size
       << ", disparities " << pair.params().min_disparity << ".." << pair.params().maxDisparity()
       << "; auto converged in " << auto_frames << " frames\n";
  *settings_text = text.str();
  return results;
}

std::string settingsList(const std::vector<double>& settings) {
  std::ostringstream text;
  for (size_t i = 0; i < settings.size(); ++i) {
    text << (i ? " " : "") << std::lround(settings[i] * 10.0) / 10.0;
  }
  return text.str();
}

JsonObject jsonOf(const std::map<std::string, Quality>& results, bool with_settings) {
  JsonObject json;
  for (const auto& m : kMethods) {
    const Quality& q = results.at(m);
    JsonObject method;
    const PairedBad2& p = q.paired;
    method.add("valid", q.valid, 5)
        .add("bad2", q.bad2, 5)
        .add("coverage", q.coverage, 5)
        .add("common", p.common(), 5)
        .add("bad2_common", p.bad2Common(), 5)
        .add("single_bad2_common", p.singleBad2Common(), 5)
        .add("equal_valid", p.equalValid(), 5)
        .add("bad2_equal", p.bad2Equal(), 5)
        .add("single_bad2_equal", p.singleBad2Equal(), 5);
    if (with_settings) method.add("settings", q.settings, 5);
    json.add(m, method);
  }
  return json;
}

// A share as a percentage with `digits` decimals; "-" when there is none (NaN).
std::string percent(double share, int digits) {
  if (std::isnan(share)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f%%", digits, 100 * share);
  return text;
}

void printTable(const std::map<std::string, Quality>& results) {
  const double single = results.at("single").coverage;
  std::printf(
      "| method | valid | bad-2 | good coverage | x single | both match | bad-2 there: method /"
      " single | equal count | bad-2 there: method / single | settings |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& m : kMethods) {
    const Quality& q = results.at(m);
    const PairedBad2& p = q.paired;
    std::printf("| %s | %.1f%% | %.2f%% | %.1f%% | %.2f | %s | %s / %s | %s | %s / %s | %s |\n",
                m.c_str(), 100 * q.valid, 100 * q.bad2, 100 * q.coverage,
                single > 0 ? q.coverage / single : 0.0, percent(p.common(), 1).c_str(),
                percent(p.bad2Common(), 2).c_str(), percent(p.singleBad2Common(), 2).c_str(),
                percent(p.equalValid(), 1).c_str(), percent(p.bad2Equal(), 2).c_str(),
                percent(p.singleBad2Equal(), 2).c_str(), settingsList(q.settings).c_str());
  }
}

// The command line, every flag declared once with the option it sets.
CommandLine commandLine(Options* o) {
  CommandLine line("bracket_eval", kUsage);
  line.option("--contrast", &o->contrast)
      .option("--camera", &o->camera)
      .flag("--json", &o->json_only)
      .option("--sweep", &o->sweep)
      .option("--n-exposures", &o->n_exposures)
      .option("--window", &o->window)
      .positional(&o->folders);
  return line;
}

void validate(const Options& options) {
  if (options.folders.empty()) {
    throw std::invalid_argument(std::string("no FOLDER given; ") + kUsage);
  }
  checkFlag({"--contrast", 1.0, 1e6}, options.contrast);
  camera::parseSimCameraPreset(options.camera);  // throws naming the presets
  checkFlag({"--sweep", kMinSweepSettings, kMaxSweepSettings}, options.sweep);
  // One setting is no bracket; the most, the camera's (its cycle's range).
  checkFlag({"--n-exposures", 2, exposure::ranges::kNExposures.max}, options.n_exposures);
}

// The tool, on options that validate().
int run(Options& options, const CommandLine& /*line*/) {
  if (!options.json_only) {
    camera::SimStereoCameraOptions camera;
    camera::applySimCameraPreset(camera::parseSimCameraPreset(options.camera), &camera);
    std::printf(
        "bracket_eval: contrast %g:1, camera %s (sensor response %s, glare %.0f%%), "
        "single = oracle over %d settings, nE = %d, adaptive probe %d settings, "
        "bad-2 threshold %g px, one frame per setting, matcher window %d\n",
        options.contrast, options.camera.c_str(), sim::toString(camera.sensor.response).c_str(),
        100 * camera.glare.scatteredFraction(), options.sweep, options.n_exposures,
        exposure::SchedulerConfig().probe_settings, kBadThresholdPx, options.window);
    std::fflush(stdout);
  }
  Progress progress("bracket_eval", options.folders.size() * kMethods.size());
  std::vector<std::map<std::string, Quality>> all;
  std::vector<std::string> texts;
  for (const auto& folder : options.folders) {
    std::string text;
    all.push_back(evaluate(folder, options, progress, &text));
    texts.push_back(text);
  }
  if (!options.json_only) {
    for (size_t i = 0; i < all.size(); ++i) {
      std::printf("\n%s", texts[i].c_str());
      printTable(all[i]);
    }
  }
  if (all.size() == 1) {
    std::cout << jsonOf(all.front(), true).str() << std::endl;
    return 0;
  }
  // Several folders: the geometric mean over them, and each one.
  std::map<std::string, Quality> mean;
  for (const auto& m : kMethods) {
    Quality q;
    for (const auto& r : all) {
      q.valid += std::log(std::max(r.at(m).valid, 1e-6));
      q.bad2 += std::log(std::max(r.at(m).bad2, 1e-6));
      q.coverage += std::log(std::max(r.at(m).coverage, 1e-6));
      q.paired += r.at(m).paired;  // the paired rates pool the scenes' pixels
    }
    const double n = static_cast<double>(all.size());
    q.valid = std::exp(q.valid / n);
    q.bad2 = std::exp(q.bad2 / n);
    q.coverage = std::exp(q.coverage / n);
    mean[m] = q;
  }
  if (!options.json_only) {
    std::printf(
        "\ngeometric mean over %zu scenes (both match, equal count: pooled over their "
        "pixels)\n",
        all.size());
    printTable(mean);
  }
  JsonObject json = jsonOf(mean, false);
  JsonObject scenes;
  for (size_t i = 0; i < all.size(); ++i) {
    std::string name = options.folders[i];
    while (!name.empty() && name.back() == '/') name.pop_back();
    scenes.add(name.substr(name.find_last_of('/') + 1), jsonOf(all[i], true));
  }
  std::cout << json.add("scenes", scenes).str() << std::endl;
  return 0;
}

}  // namespace
}  // namespace hdr_stereo::eval

int main(int argc, char** argv) {
  using namespace hdr_stereo::eval;
  return runTool("bracket_eval", argc, argv, commandLine, validate, run);
}
