// corner_experiment: the paper's static-camera tests (Sec. V-C) on the
// simulated corner_lamp scene, with the package's own camera model, scheduler
// and matcher (no ROS).
//   Table I: valid disparities and mean confidence of five merged frames for
//            auto exposure, the best fixed exposure and bracketing.
//   Fig. 5:  the lamp off, on from 10 s to 20 s, off again: merged five-frame
//            sets over time for auto, bracketing (cycle with limit probing),
//            a fixed exposure for low light and one for bright light.
// usage: corner_experiment [--out DIR] [--camera realistic|ideal] [--scene FILE] [--duration S]
//                          [--width W --height H]
// Writes DIR/table1.md, DIR/table1_disparity.png, DIR/fig5.csv, DIR/fig5.png.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment_rig.h"
#include "hdr_stereo/common/line_plot.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_statistics.h"

namespace hs = hdr_stereo;

namespace {

struct Options {
  std::string out = "results/corner";
  std::string scene = std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/corner_lamp.yaml";
  double duration_s = 30.0;
  double lamp_on_s = 10.0;
  double lamp_off_s = 20.0;
  std::string camera = "realistic";  // simulated camera preset: realistic or ideal
  int width = 640;
  int height = 480;
  int frames_per_set = 5;  // the paper merges five frames for every technique
};

using hs::experiments::evenSettings;
using hs::experiments::ExperimentRig;

ExperimentRig makeRig(const Options& options, bool lamp_on_always,
                      hs::exposure::ExposureMode mode = hs::exposure::ExposureMode::kFixed,
                      double fixed_setting = 50.0) {
  hs::experiments::RigOptions rig;
  rig.scene = options.scene;
  rig.camera = options.camera;
  rig.width = options.width;
  rig.height = options.height;
  if (!lamp_on_always) rig.lamp_schedules["halogen"] = {{options.lamp_on_s, options.lamp_off_s}};
  rig.scheduler.mode = mode;
  rig.scheduler.fixed_setting = fixed_setting;
  return ExperimentRig(rig);
}

struct TechniqueResult {
  std::string name;
  hs::stereo::DisparityStatistics stats;
  hs::stereo::DisparityImage merged;
};

// The setting (of `candidates`) whose single settled frame has the most valid disparities.
double bestFixedSetting(ExperimentRig& rig, const std::vector<double>& candidates) {
  double best = candidates.front();
  uint32_t best_count = 0;
  for (double setting : candidates) {
    const auto stats = hs::stereo::computeStatistics(rig.match(rig.grabSettled(setting)));
    if (stats.valid_count > best_count) {
      best_count = stats.valid_count;
      best = setting;
    }
  }
  return best;
}

std::vector<TechniqueResult> tableOne(const Options& options, std::ostream& report) {
  const std::vector<double> bracket = evenSettings(options.frames_per_set);
  std::vector<TechniqueResult> results;

  {  // Auto: let the grey-world loop settle for 4 s, then take five frames.
    auto rig = makeRig(options, true, hs::exposure::ExposureMode::kAuto);
    for (int i = 0; i < 100; ++i) rig.step();
    std::vector<hs::stereo::DisparityImage> set;
    for (int i = 0; i < options.frames_per_set; ++i) set.push_back(rig.match(rig.step()));
    auto merged = hs::stereo::mergeByConfidence(set);
    results.push_back({"Auto", hs::stereo::computeStatistics(merged), merged});
  }
  double best_fixed = 0.0;
  {  // Best fixed: the best of the bracketed settings, five frames at it.
    auto rig = makeRig(options, true);
    best_fixed = bestFixedSetting(rig, bracket);
    std::vector<hs::stereo::DisparityImage> set;
    set.push_back(rig.match(rig.grabSettled(best_fixed)));
    while (static_cast<int>(set.size()) < options.frames_per_set)
      set.push_back(rig.match(rig.grab()));
    auto merged = hs::stereo::mergeByConfidence(set);
    results.push_back({"Best fixed manual", hs::stereo::computeStatistics(merged), merged});
  }
  {  // Bracketed: five exposures over the full shutter and gain range.
    auto rig = makeRig(options, true);
    std::vector<hs::stereo::DisparityImage> set;
    for (double setting : bracket) set.push_back(rig.match(rig.grabSettled(setting)));
    auto merged = hs::stereo::mergeByConfidence(set);
    results.push_back({"Bracketed", hs::stereo::computeStatistics(merged), merged});
  }

  report << "## Table I: static corner, lamp on, five frames merged per technique\n\n"
         << "Simulated corner_lamp, " << options.width << "x" << options.height
         << ", matcher defaults (window 15, 64 disparities). Bracket settings:";
  for (double s : bracket) report << " " << s;
  report << "; best fixed setting " << best_fixed << ".\n\n"
         << "| Exposure method | Mean confidence | Valid disparities | Valid fraction |\n"
         << "|---|---|---|---|\n";
  for (const auto& r : results) {
    report << "| " << r.name << " | " << std::fixed << std::setprecision(0)
           << r.stats.mean_confidence << " | " << r.stats.valid_count << " | "
           << std::setprecision(3) << r.stats.valid_fraction << " |\n";
  }
  report << "\nPaper (real camera): Auto 530 / 22104, Best fixed 795 / 48916, "
            "Bracketed 1248 / 97993 (mean confidence / valid disparities).\n";
  report << std::defaultfloat;
  return results;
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

struct Timeline {
  std::string name;
  cv::Scalar colour;
  std::vector<double> time_s;
  std::vector<double> valid_count;
};

// Fig. 5: one technique over the lamp schedule; a point per merged set: for
// bracketing each full set of the cycle's nE exposures (as stereo_node merges
// them), for the others (and probe frames) groups of five consecutive frames.
Timeline runTimeline(const Options& options, const std::string& name, cv::Scalar colour,
                     hs::exposure::ExposureMode mode, double fixed_setting) {
  auto rig = makeRig(options, false, mode, fixed_setting);
  Timeline timeline{name, colour, {}, {}};
  hs::stereo::CycleMerger merger(options.frames_per_set);
  while (rig.camera().nextFrameTime() < options.duration_s) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    const auto& label = rig.lastLabel();
    const bool cycling = label.role == hs::exposure::FrameRole::kCycle;
    if (merger.add(disparity, cycling ? label.cycle_index : 0, cycling ? label.n_exposures : 0)) {
      timeline.time_s.push_back(frame.stamp_s);
      timeline.valid_count.push_back(hs::stereo::computeStatistics(merger.merged()).valid_count);
    }
  }
  return timeline;
}

void figureFive(const Options& options, std::ostream& report) {
  double fixed_low = 0.0, fixed_bright = 0.0;
  {
    Options off = options;
    off.lamp_on_s = off.lamp_off_s = 1e9;  // lamp never on
    auto rig = makeRig(off, false);
    fixed_low = bestFixedSetting(rig, evenSettings(21));
    auto lit = makeRig(options, true);
    fixed_bright = bestFixedSetting(lit, evenSettings(21));
  }
  std::vector<Timeline> timelines;
  timelines.push_back(runTimeline(options, "auto", cv::Scalar(0, 140, 255),
                                  hs::exposure::ExposureMode::kAuto, 50.0));
  timelines.push_back(runTimeline(options, "cycle", cv::Scalar(200, 0, 0),
                                  hs::exposure::ExposureMode::kBracket, 50.0));
  timelines.push_back(runTimeline(options, "fixed low light", cv::Scalar(0, 160, 0),
                                  hs::exposure::ExposureMode::kFixed, fixed_low));
  timelines.push_back(runTimeline(options, "fixed bright light", cv::Scalar(160, 0, 160),
                                  hs::exposure::ExposureMode::kFixed, fixed_bright));

  std::ofstream csv(options.out + "/fig5.csv");
  csv << "technique,time_s,valid_count\n";
  std::vector<hs::PlotSeries> series;
  report << "\n## Fig. 5: lamp off, on " << options.lamp_on_s << "-" << options.lamp_off_s
         << " s, off; valid disparities of merged five-frame sets\n\n"
         << "Fixed low light: setting " << fixed_low << "; fixed bright light: setting "
         << fixed_bright
         << (fixed_low == fixed_bright ? " (the same setting: their curves coincide)" : "")
         << ".\n\n"
         << "| Technique | mean N lamp off (before) | mean N lamp on | mean N lamp off (after) |\n"
         << "|---|---|---|---|\n";
  for (const auto& t : timelines) {
    double sums[3] = {0, 0, 0};
    int counts[3] = {0, 0, 0};
    for (size_t i = 0; i < t.time_s.size(); ++i) {
      csv << t.name << "," << t.time_s[i] << "," << t.valid_count[i] << "\n";
      const int phase = t.time_s[i] < options.lamp_on_s    ? 0
                        : t.time_s[i] < options.lamp_off_s ? 1
                                                           : 2;
      sums[phase] += t.valid_count[i];
      ++counts[phase];
    }
    report << "| " << t.name;
    for (int p = 0; p < 3; ++p)
      report << " | " << std::lround(counts[p] ? sums[p] / counts[p] : 0.0);
    report << " |\n";
    series.push_back({t.name, t.time_s, t.valid_count, t.colour});
  }
  hs::PlotOptions plot;
  plot.title = "corner_lamp: valid disparities of merged 5-frame sets";
  plot.x_label = "time [s]";
  plot.y_label = "valid disparities";
  plot.shaded_x = {{options.lamp_on_s, options.lamp_off_s}};
  plot.shaded_label = "lamp on";
  cv::imwrite(options.out + "/fig5.png", hs::renderLinePlot(series, plot));
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--out")
      options.out = value();
    else if (arg == "--scene")
      options.scene = value();
    else if (arg == "--duration")
      options.duration_s = std::stod(value());
    else if (arg == "--camera")
      options.camera = value();
    else if (arg == "--width")
      options.width = std::stoi(value());
    else if (arg == "--height")
      options.height = std::stoi(value());
    else
      throw std::invalid_argument("unknown argument " + arg +
                                  " (known: --out --camera --scene --duration --width --height)");
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    hs::experiments::createOutputDirectory(options.out);
    std::ostringstream report;
    report << "# corner_lamp experiments (paper Sec. V-C)\n\n";
    const auto results = tableOne(options, report);
    writeDisparityMontage(results, options.out + "/table1_disparity.png");
    figureFive(options, report);
    std::ofstream(options.out + "/report.md") << report.str();
    std::cout << report.str() << "\nWritten to " << options.out << "/\n";
  } catch (const std::exception& error) {
    std::cerr << "corner_experiment: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
