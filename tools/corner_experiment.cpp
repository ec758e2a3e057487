// corner_experiment: the paper's static-camera tests (Sec. V-C) on the
// simulated corner_lamp scene, with the package's own camera model, scheduler
// and matcher (no ROS).
//   Table I: valid disparities and mean confidence of five merged frames for
//            auto exposure, the best fixed exposure and bracketing.
//   Fig. 5:  the lamp off, on at 11.3 s, off at 21.7 s (off the probe grid):
//            merged sets over time and recovery after each switch for auto,
//            the best fixed exposure for the dark and for the lit scene, the
//            paper's cycle with limit probing, the full-range bracket and the
//            adaptive cycle.
// usage: kUsage below (corner_experiment --help).
// Writes DIR/report.md, DIR/table1_disparity.png and DIR/fig5.csv (per merged
// set: technique, time_s, valid_count, bad2; tools/plot_figures DIR draws
// fig5.png from it); prints the report and, as its last line, one JSON object
// {"table1": {auto, best_fixed, bracketed: {valid, mean_confidence, bad2},
// best_fixed_setting, auto_target, auto_valid_by_target: {target: valid}},
// "fig5": {auto_target, technique: {lamp_off_before, lamp_on,
// lamp_off_after, recovery_s: [on, off], bad2: [off before, on, off after]}}}
// Auto is the best of --auto-targets (a camera aims at mid-grey output, the
// grey world's default 0.18 is a reflectance), named in the report and JSON.
// ("fig5" left out with --table1-only).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/eval/experiment_rig.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"

namespace hdr_stereo::eval {
namespace {

constexpr int kAutoSettleFrames = 100;  // 4 s at 25 Hz: the grey-world loop converges well before

const char kUsage[] =
    "usage: corner_experiment [--out DIR] [--camera realistic|ideal] [--scene FILE] [--duration "
    "S]\n"
    "                         [--width W --height H] [--lamp-on S --lamp-off S]\n"
    "                         [--techniques a,b,...] [--fixed-sweep N] [--table1-only]\n"
    "                         [--auto-targets T,...] [--auto-metering average|centre_weighted]\n"
    "--auto-targets: auto exposure's grey-world targets (fraction of full scale); Table I and\n"
    "Fig. 5 give auto's best of them, naming it (default 0.18,0.3,0.4,0.5)\n"
    "                         [--without effect,...] (effects of the camera preset taken back)";

struct Options {
  std::string out = "results/corner";
  std::string scene = "corner_lamp";  // a shipped scene (resolveScenePath) or a file
  double duration_s = 30.0;
  // Off the 5 s probe grid (probes start at 0, 5, 10, ...): each switch falls
  // inside a paper probe, the worst case for it.
  double lamp_on_s = 11.3;
  double lamp_off_s = 21.7;
  std::string camera = "realistic";  // simulated camera preset: realistic or ideal
  std::vector<std::string> without;  // effects of the preset taken back (simCameraEffects)
  int width = 640;
  int height = 480;
  int frames_per_set = 5;  // the paper merges five frames for every technique
  int fixed_sweep = 21;    // settings over the full range Table I's best fixed is chosen from
  bool table1_only = false;
  // Auto exposure at each target (Table I: the one with most valid disparities,
  // Fig. 5: the one with the highest mean N over the run), metered so.
  std::vector<double> auto_targets = parseAutoTargets(kAutoTargetSweep);
  std::string auto_metering = "average";
  std::vector<ExposureTechnique> techniques =
      parseTechniques("auto,fixed_dark,fixed_lit,paper,full_bracket,adaptive");
};

ExperimentRig makeRig(const Options& options, bool lamp_on_always,
                      exposure::ExposureMode mode = exposure::ExposureMode::kFixed,
                      double fixed_setting = 50.0, double auto_target = 0.18) {
  RigOptions rig;
  rig.scene = options.scene;
  rig.camera = options.camera;
  rig.without = options.without;
  rig.width = options.width;
  rig.height = options.height;
  if (!lamp_on_always) rig.lamp_schedules["halogen"] = {{options.lamp_on_s, options.lamp_off_s}};
  rig.scheduler.mode = mode;
  rig.scheduler.fixed_setting = fixed_setting;
  rig.scheduler.auto_target = auto_target;
  rig.scheduler.auto_metering = parseAutoMetering(options.auto_metering);
  return ExperimentRig(rig);
}

struct TechniqueResult {
  std::string name;
  std::string key;  // its name in the JSON
  stereo::DisparityStatistics stats;
  stereo::DisparityImage merged;
  stereo::DisparityQuality quality;  // against the simulator's ground truth
};

// The merged set's statistics and its quality against the rig's ground truth
// (the static scene's, from the last frame grabbed).
TechniqueResult resultOf(const std::string& name, const std::string& key, ExperimentRig& rig,
                         const std::vector<stereo::DisparityImage>& set) {
  auto merged = stereo::mergeByConfidence(set);
  const auto quality =
      stereo::evaluateDisparity(merged.disparity, rig.camera().groundTruthDisparity());
  return {name, key, stereo::computeStatistics(merged), merged, quality};
}

// The setting (of `candidates`) whose single settled frame has the most valid disparities.
double bestFixedSetting(ExperimentRig& rig, const std::vector<double>& candidates) {
  double best = candidates.front();
  uint32_t best_count = 0;
  for (double setting : candidates) {
    const auto stats = stereo::computeStatistics(rig.match(rig.grabSettled(setting)));
    if (stats.valid_count > best_count) {
      best_count = stats.valid_count;
      best = setting;
    }
  }
  return best;
}

// Auto at each target of the sweep: its valid disparities, and the best target.
struct AutoSweep {
  std::vector<double> targets;
  std::vector<uint32_t> valid;
  double best_target = 0.0;
};

std::string targetText(double target) {
  std::ostringstream text;
  text << target;
  return text.str();
}

std::vector<TechniqueResult> tableOne(const Options& options, std::ostream& report,
                                      Progress& progress, double* best_fixed_setting,
                                      AutoSweep* sweep) {
  const std::vector<double> bracket = evenSettings(options.frames_per_set);
  std::vector<TechniqueResult> results;

  {  // Auto: at each target let the grey-world loop settle (kAutoSettleFrames),
     // then take five frames; the target with the most valid disparities is auto's.
    progress.step("Table I, auto at " + autoTargetNames(options.auto_targets));
    std::optional<TechniqueResult> best;
    for (double target : options.auto_targets) {
      auto rig = makeRig(options, true, exposure::ExposureMode::kAuto, 50.0, target);
      for (int i = 0; i < kAutoSettleFrames; ++i) rig.step();
      std::vector<stereo::DisparityImage> set;
      while (static_cast<int>(set.size()) < options.frames_per_set) {
        const auto frame = rig.step();
        // As stereo_node: a frame with its eyes apart is not matched.
        if (rig.lastExposure().transition == exposure::ExposureTransition::kEyesApart) continue;
        set.push_back(rig.match(frame));
      }
      auto result = resultOf("Auto (target " + targetText(target) + ")", "auto", rig, set);
      sweep->targets.push_back(target);
      sweep->valid.push_back(result.stats.valid_count);
      if (!best || result.stats.valid_count > best->stats.valid_count) {
        best = std::move(result);
        sweep->best_target = target;
      }
    }
    results.push_back(std::move(*best));
  }
  double best_fixed = 0.0;
  {  // Best fixed: the best of a sweep over the full range, five frames at it.
    auto rig = makeRig(options, true);
    progress.step("Table I, best fixed of " + std::to_string(options.fixed_sweep) + " settings");
    best_fixed = bestFixedSetting(rig, evenSettings(options.fixed_sweep));
    std::vector<stereo::DisparityImage> set;
    set.push_back(rig.match(rig.grabSettled(best_fixed)));
    while (static_cast<int>(set.size()) < options.frames_per_set)
      set.push_back(rig.match(rig.grab()));
    results.push_back(resultOf("Best fixed manual", "best_fixed", rig, set));
  }
  {  // Bracketed: five exposures over the full shutter and gain range.
    progress.step("Table I, bracketed");
    auto rig = makeRig(options, true);
    std::vector<stereo::DisparityImage> set;
    for (double setting : bracket) set.push_back(rig.match(rig.grabSettled(setting)));
    results.push_back(resultOf("Bracketed", "bracketed", rig, set));
  }

  const stereo::MatcherParams matcher;  // the rig's matcher runs at the defaults
  report << "## Table I: static corner, lamp on, " << options.frames_per_set
         << " frames merged per technique\n\n"
         << "Scene " << options.scene << ", camera preset " << options.camera
         << (options.without.empty() ? "" : " without " + joinList(options.without)) << ", "
         << options.width << "x" << options.height << ", matcher window " << matcher.window_size
         << ", disparities " << matcher.min_disparity << ".." << matcher.maxDisparity()
         << ". Bracket settings:";
  for (double s : bracket) report << " " << s;
  report << "; best fixed setting " << best_fixed << " (most valid disparities of "
         << options.fixed_sweep << " settings over the full range); auto after "
         << kAutoSettleFrames << " frames of the grey-world loop (" << options.auto_metering
         << " metering), the best of its targets:";
  for (size_t i = 0; i < sweep->targets.size(); ++i) {
    report << (i ? ", " : " ") << sweep->targets[i] << " (" << sweep->valid[i] << " valid)";
  }
  report << ". Bad-2: valid pixels more than 2 px from the simulator's true disparity.\n\n"
         << "| Exposure method | Mean confidence | Valid disparities | Valid fraction | Bad-2 |\n"
         << "|---|---|---|---|---|\n";
  for (const auto& r : results) {
    report << "| " << r.name << " | " << std::fixed << std::setprecision(0)
           << r.stats.mean_confidence << " | " << r.stats.valid_count << " | "
           << std::setprecision(3) << r.stats.valid_fraction << " | " << std::setprecision(2)
           << 100.0 * r.quality.bad_rate() << "% |\n";
  }
  report << "\nPaper (real camera): Auto 530 / 22104, Best fixed 795 / 48916, "
            "Bracketed 1248 / 97993 (mean confidence / valid disparities).\n";
  report << std::defaultfloat << std::setprecision(6);  // the stream's defaults for what follows
  *best_fixed_setting = best_fixed;
  return results;
}

// Table I as JSON: {auto, best_fixed, bracketed: {valid, mean_confidence,
// bad2}, best_fixed_setting}.
JsonObject tableOneJson(const std::vector<TechniqueResult>& results, double best_fixed,
                        const AutoSweep& sweep) {
  JsonObject json;
  for (const auto& r : results) {
    json.add(r.key, JsonObject()
                        .add("valid", r.stats.valid_count)
                        .add("mean_confidence", std::lround(r.stats.mean_confidence))
                        .add("bad2", r.quality.bad_rate(), 5));
  }
  JsonObject by_target;
  for (size_t i = 0; i < sweep.targets.size(); ++i) {
    by_target.add(targetText(sweep.targets[i]), sweep.valid[i]);
  }
  return json.add("best_fixed_setting", best_fixed)
      .add("auto_target", sweep.best_target)
      .add("auto_valid_by_target", by_target);
}

cv::Mat colourDisparity(const cv::Mat& disparity, double max_disparity) {
  cv::Mat scaled(disparity.size(), CV_8UC1, cv::Scalar(0));
  cv::Mat valid = disparity == disparity;  // false at NaN
  disparity.convertTo(scaled, CV_8UC1, 255.0 / max_disparity);
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_JET);
  coloured.setTo(cv::Scalar(0, 0, 0), ~valid);
  return coloured;
}

void writeDisparityMontage(const std::vector<TechniqueResult>& results, const std::string& path) {
  std::vector<cv::Mat> tiles;
  for (const auto& r : results) {
    cv::Mat tile = colourDisparity(r.merged.disparity, 64.0);
    std::ostringstream label;
    label << r.name << ": " << r.stats.valid_count << " valid";
    cv::putText(tile, label.str(), cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    cv::resize(tile, tile, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    tiles.push_back(tile);
  }
  cv::Mat montage;
  cv::hconcat(tiles, montage);
  cv::imwrite(path, montage);
}

// Fig. 5: one technique over the lamp schedule. Frames are merged by the rule
// stereo_node uses (CycleMerger by the scheduler's merge tag): the cycle's full
// sets, an adaptive probe's frames as a set of their own, other frames in
// groups of five; the paper's probe frames are not merged.
struct Timeline {
  std::string name;
  std::vector<double> time_s;       // end of each merged set [s]
  std::vector<double> start_s;      // its first frame [s]
  std::vector<double> valid_count;  // N of each merged set
  // Each merged set against the simulator's ground truth (the static scene's).
  std::vector<stereo::DisparityQuality> quality;
  std::vector<double> frame_time_s;
  std::vector<double> frame_set_n;  // per frame, N of the merged set it is part of (0: none)
};

Timeline runTimeline(const Options& options, ExposureTechnique technique, double fixed_setting,
                     double auto_target = 0.18) {
  RigOptions rig_options;
  rig_options.scene = options.scene;
  rig_options.camera = options.camera;
  rig_options.without = options.without;
  rig_options.width = options.width;
  rig_options.height = options.height;
  rig_options.lamp_schedules["halogen"] = {{options.lamp_on_s, options.lamp_off_s}};
  rig_options.scheduler = schedulerFor(technique, fixed_setting);
  rig_options.scheduler.auto_target = auto_target;
  rig_options.scheduler.auto_metering = parseAutoMetering(options.auto_metering);
  ExperimentRig rig(rig_options);
  Timeline t{techniqueName(technique), {}, {}, {}, {}, {}, {}};
  stereo::CycleMerger merger(options.frames_per_set);
  std::vector<size_t> merged_frames;  // indices of the frames given to the merger
  while (rig.camera().nextFrameTime() < options.duration_s) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    const auto& label = rig.lastLabel();
    t.frame_time_s.push_back(frame.stamp_s);
    t.frame_set_n.push_back(0.0);
    if (label.merge.kind == stereo::MergeTag::Kind::kNone) continue;  // a lost place counts
    merged_frames.push_back(t.frame_time_s.size() - 1);
    if (!merger.add(disparity, label.merge)) continue;
    const double n = stereo::computeStatistics(merger.merged()).valid_count;
    // A set is the frames given to the merger since the last one it dropped.
    const size_t k = static_cast<size_t>(merger.mergedFrames());
    for (size_t i = merged_frames.size() - k; i < merged_frames.size(); ++i) {
      t.frame_set_n[merged_frames[i]] = n;
    }
    t.time_s.push_back(frame.stamp_s);
    t.start_s.push_back(t.frame_time_s[merged_frames[merged_frames.size() - k]]);
    t.valid_count.push_back(n);
    t.quality.push_back(
        stereo::evaluateDisparity(merger.merged().disparity, rig.camera().groundTruthDisparity()));
  }
  return t;
}

constexpr double kSteadyWindowS = 3.0;  // a phase's end: its level is the median N here
constexpr double kRecovered = 0.9;      // recovered: a set at this fraction of that level

struct PhaseSummary {
  double mean[3] = {0, 0, 0};  // lamp off before, on, off after
  double bad2[3] = {0, 0, 0};  // bad-2 rate of the sets ending in each phase, pooled
  std::vector<double> recovery_s;
};

// Per phase the mean over its frames of their merged set's N (a frame no set
// uses counts 0, so a probe's dead time costs what it costs). Recovery after
// a switch: from the switch to the end of the first set taken wholly after it
// whose N reaches 90% of the technique's own level at the end of that phase
// (median of its sets in the phase's last 3 s); the phase length if none does.
PhaseSummary summarise(const Timeline& t, const Options& options) {
  const double bounds[4] = {0.0, options.lamp_on_s, options.lamp_off_s, options.duration_s};
  PhaseSummary summary;
  for (int p = 0; p < 3; ++p) {
    double sum = 0.0;
    int frames = 0;
    for (size_t i = 0; i < t.frame_time_s.size(); ++i) {
      if (t.frame_time_s[i] >= bounds[p] && t.frame_time_s[i] < bounds[p + 1]) {
        sum += t.frame_set_n[i];
        ++frames;
      }
    }
    summary.mean[p] = frames ? sum / frames : 0.0;
    long bad = 0, known = 0;
    for (size_t i = 0; i < t.time_s.size(); ++i) {
      if (t.time_s[i] >= bounds[p] && t.time_s[i] < bounds[p + 1]) {
        bad += t.quality[i].bad;
        known += t.quality[i].valid_known;
      }
    }
    summary.bad2[p] = known ? static_cast<double>(bad) / known : 0.0;
  }
  for (int p = 1; p < 3; ++p) {
    std::vector<double> steady;
    for (size_t i = 0; i < t.time_s.size(); ++i) {
      if (t.time_s[i] >= bounds[p + 1] - kSteadyWindowS && t.time_s[i] < bounds[p + 1])
        steady.push_back(t.valid_count[i]);
    }
    double recovery = bounds[p + 1] - bounds[p];
    if (!steady.empty()) {
      std::nth_element(steady.begin(), steady.begin() + steady.size() / 2, steady.end());
      const double level = steady[steady.size() / 2];
      for (size_t i = 0; i < t.time_s.size(); ++i) {
        if (t.start_s[i] >= bounds[p] && t.time_s[i] < bounds[p + 1] &&
            t.valid_count[i] >= kRecovered * level) {
          recovery = t.time_s[i] - bounds[p];
          break;
        }
      }
    }
    summary.recovery_s.push_back(recovery);
  }
  return summary;
}

JsonObject figureFive(const Options& options, std::ostream& report, Progress& progress) {
  double fixed_dark = 0.0, fixed_lit = 0.0;
  {
    Options off = options;
    off.lamp_on_s = off.lamp_off_s = 1e9;  // lamp never on
    auto rig = makeRig(off, false);
    progress.step("Fig. 5, best fixed settings for the lamp off and on");
    fixed_dark = bestFixedSetting(rig, evenSettings(options.fixed_sweep));
    auto lit = makeRig(options, true);
    fixed_lit = bestFixedSetting(lit, evenSettings(options.fixed_sweep));
  }
  const std::vector<ExposureTechnique> fig5_techniques = {
      ExposureTechnique::kAuto,  ExposureTechnique::kFixedDark,   ExposureTechnique::kFixedLit,
      ExposureTechnique::kPaper, ExposureTechnique::kFullBracket, ExposureTechnique::kAdaptive};
  std::vector<Timeline> timelines;
  double fig5_auto_target = 0.0;
  std::vector<double> fig5_auto_mean;  // per target, the mean N over the run's frames
  for (const auto technique : options.techniques) {
    if (std::find(fig5_techniques.begin(), fig5_techniques.end(), technique) ==
        fig5_techniques.end()) {
      throw std::invalid_argument("corner_experiment: technique " + techniqueName(technique) +
                                  " is not one of Fig. 5's");
    }
    const double fixed = technique == ExposureTechnique::kFixedLit ? fixed_lit : fixed_dark;
    progress.step("Fig. 5, " + techniqueName(technique));
    if (technique != ExposureTechnique::kAuto) {
      timelines.push_back(runTimeline(options, technique, fixed));
      continue;
    }
    // Auto: the target whose run has the highest mean N over its frames.
    std::optional<Timeline> best;
    double best_mean = -1.0;
    for (double target : options.auto_targets) {
      Timeline t = runTimeline(options, technique, fixed, target);
      double sum = 0.0;
      for (double n : t.frame_set_n) sum += n;
      const double mean = t.frame_set_n.empty() ? 0.0 : sum / t.frame_set_n.size();
      fig5_auto_mean.push_back(mean);
      if (mean > best_mean) {
        best_mean = mean;
        fig5_auto_target = target;
        best = std::move(t);
      }
    }
    timelines.push_back(std::move(*best));
  }

  std::ofstream csv(options.out + "/fig5.csv");
  csv << "technique,time_s,valid_count,bad2\n";
  report << "\n## Fig. 5: lamp off, on " << options.lamp_on_s << "-" << options.lamp_off_s
         << " s, off; valid disparities of merged sets\n\n"
         << "fixed_dark: setting " << fixed_dark << " (best with the lamp off of "
         << options.fixed_sweep << " settings over the full range); fixed_lit: setting "
         << fixed_lit << " (best with it on"
         << (fixed_dark == fixed_lit ? "; the same setting, so their curves coincide" : "") << ")."
         << (fig5_auto_mean.empty()
                 ? std::string()
                 : " auto: target " + targetText(fig5_auto_target) + ", the best of");
  for (size_t i = 0; i < fig5_auto_mean.size(); ++i) {
    report << (i ? ", " : " ") << options.auto_targets[i] << " (mean N "
           << std::lround(fig5_auto_mean[i]) << ")";
  }
  report << (fig5_auto_mean.empty() ? ""
                                    : " over the run (" + options.auto_metering + " metering).")
         << " Mean over each phase's frames of the N of the"
         << " merged set each frame is part of (0 for frames no set uses); recovery: switch to"
         << " the first set at " << 100.0 * kRecovered << "% of the technique's level in the"
         << " phase's last " << kSteadyWindowS << " s. Bad-2:"
         << " of the valid pixels of the sets that end in the phase, those more than 2 px from"
         << " the simulator's true disparity.\n\n"
         << "| Technique | mean N lamp off (before) | bad-2 | mean N lamp on | bad-2 |"
            " mean N lamp off (after) | bad-2 | recovery on [s] | recovery off [s] |\n"
         << "|---|---|---|---|---|---|---|---|---|\n";
  JsonObject json;
  if (!fig5_auto_mean.empty()) json.add("auto_target", fig5_auto_target);
  for (const auto& t : timelines) {
    for (size_t i = 0; i < t.time_s.size(); ++i) {
      csv << t.name << "," << t.time_s[i] << "," << t.valid_count[i] << ","
          << t.quality[i].bad_rate() << "\n";
    }
    const PhaseSummary s = summarise(t, options);
    report << "| " << t.name;
    for (int p = 0; p < 3; ++p) {
      // Bad-2 here is a few pixels in 10^5: four decimals of a percent show it.
      report << " | " << std::lround(s.mean[p]) << " | " << std::fixed << std::setprecision(4)
             << 100.0 * s.bad2[p] << "%" << std::defaultfloat;
    }
    for (double r : s.recovery_s) report << " | " << std::fixed << std::setprecision(2) << r;
    report << std::defaultfloat << " |\n";
    std::vector<double> recovery;  // to the 10 ms the report shows
    for (double r : s.recovery_s) recovery.push_back(std::round(100.0 * r) / 100.0);
    json.add(t.name, JsonObject()
                         .add("lamp_off_before", std::lround(s.mean[0]))
                         .add("lamp_on", std::lround(s.mean[1]))
                         .add("lamp_off_after", std::lround(s.mean[2]))
                         .add("recovery_s", recovery)
                         .add("bad2", std::vector<double>(s.bad2, s.bad2 + 3), 5));
  }
  return json;
}

// The command line, every flag declared once with the option it sets.
CommandLine commandLine(Options* o) {
  CommandLine line("corner_experiment", kUsage);
  line.option("--out", &o->out)
      .option("--camera", &o->camera)
      .option("--scene", &o->scene)
      .option("--duration", &o->duration_s)
      .option("--width", &o->width)
      .option("--height", &o->height)
      .option("--lamp-on", &o->lamp_on_s)
      .option("--lamp-off", &o->lamp_off_s)
      .option("--techniques", &o->techniques, parseTechniques, techniqueNames)
      .option("--fixed-sweep", &o->fixed_sweep)
      .flag("--table1-only", &o->table1_only)
      .option("--auto-targets", &o->auto_targets, parseAutoTargets, autoTargetNames)
      .option("--auto-metering", &o->auto_metering)
      .option("--without", &o->without, splitList, joinList);
  return line;
}

void validate(const Options& options) {
  camera::parseSimCameraPreset(options.camera);  // an unknown preset fails here, not mid-run
  checkFlag({"--fixed-sweep", kMinSweepSettings, kMaxSweepSettings}, options.fixed_sweep);
  parseAutoMetering(options.auto_metering);  // an unknown metering fails here
  camera::SimStereoCameraOptions check;      // unknown effect names fail here, not mid-run
  for (const auto& effect : options.without) camera::withoutSimCameraEffect(effect, &check);
}

// The tool, on options that validate().
int run(Options& options, const CommandLine& line) {
  std::cout << "corner_experiment: " << line.settings() << std::endl;
  createOutputDirectory(options.out);
  Progress progress("corner_experiment",
                    3 + (options.table1_only ? 0 : 1 + options.techniques.size()));
  std::ostringstream report;
  report << "# corner_lamp experiments (paper Sec. V-C)\n\n";
  double best_fixed = 0.0;
  AutoSweep sweep;
  const auto results = tableOne(options, report, progress, &best_fixed, &sweep);
  writeDisparityMontage(results, options.out + "/table1_disparity.png");
  JsonObject json;
  json.add("table1", tableOneJson(results, best_fixed, sweep));
  if (!options.table1_only) json.add("fig5", figureFive(options, report, progress));
  std::ofstream(options.out + "/report.md") << report.str();
  std::cout << report.str() << "\nWritten to " << options.out << "/\n";
  // Last line: the numbers as one JSON object, for scripts.
  std::cout << json.str() << std::endl;
  return 0;
}

}  // namespace
}  // namespace hdr_stereo::eval

int main(int argc, char** argv) {
  using namespace hdr_stereo::eval;
  return runTool("corner_experiment", argc, argv, commandLine, validate, run);
}
