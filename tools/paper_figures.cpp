// paper_figures: the data of the paper's figures that Table I, Fig. 5 and
// Table II (corner_experiment, drive_experiment) do not give, on the
// simulator with the package's own scheduler, prober and matcher (no ROS).
//   fig2: one probe of the static corner (lamp on): valid disparities N against
//         the exposure setting over a fine sweep, the grey-level histograms of
//         the eight probe frames, the limit prober's threshold and limits, and
//         the coverage prober's choice (fig2_sweep.csv, fig2_histograms.csv,
//         fig2_limits.csv);
//   fig3: the paper's limits and the commanded exposure along the
//         indoor-outdoor-indoor drive, for the paper's cycle and the adaptive
//         one (fig3.csv: per frame);
//   fig4: one bracket of the static corner: each exposure's disparity image
//         and their merge by confidence (fig4_disparity.png, fig4.csv).
// usage: paper_figures [--out DIR] [--camera realistic|ideal] [--figures fig2,fig3,fig4]
//                      [--corner FILE] [--drive SCENE]
// Prints the settings it used and, as its last line, one JSON object of the
// figures' numbers. scripts/plot_figures draws the CSVs.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment_rig.h"
#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hs = hdr_stereo;
using hs::experiments::ExperimentRig;

namespace {

struct Options {
  std::string out = "results/figures";
  std::string camera = "realistic";
  std::vector<std::string> figures = {"fig2", "fig3", "fig4"};
  std::string corner = std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/corner_lamp.yaml";
  std::string drive = "indoor_outdoor_indoor";
  int sweep = 41;  // fig2's fine sweep over the full range
};

ExperimentRig cornerRig(const Options& options, const hs::exposure::SchedulerConfig& scheduler) {
  hs::experiments::RigOptions rig;
  rig.scene = options.corner;
  rig.camera = options.camera;
  rig.scheduler = scheduler;
  return ExperimentRig(rig);
}

hs::exposure::SchedulerConfig fixedScheduler() {
  hs::exposure::SchedulerConfig config;
  config.mode = hs::exposure::ExposureMode::kFixed;
  return config;
}

std::string figureTwo(const Options& options) {
  const hs::exposure::SchedulerConfig defaults;
  auto rig = cornerRig(options, fixedScheduler());
  std::cerr << "paper_figures: fig2, sweep of " << options.sweep << " settings\n";
  std::ofstream sweep(options.out + "/fig2_sweep.csv");
  sweep << "setting,valid_count\n";
  for (double s : hs::exposure::probeSettings(options.sweep)) {
    const auto stats = hs::stereo::computeStatistics(rig.match(rig.grabSettled(s)));
    sweep << s << "," << stats.valid_count << "\n";
  }
  // The probe itself: eight settings, one settled frame each, as the scheduler takes them.
  const std::vector<double> probe = hs::exposure::probeSettings(defaults.probe_settings);
  std::vector<hs::exposure::ProbeSample> samples;
  std::vector<hs::stereo::ValidMask> masks;
  std::ofstream histograms(options.out + "/fig2_histograms.csv");
  histograms << "setting,grey_level,pixels\n";
  for (double s : probe) {
    const auto frame = rig.grabSettled(s);
    masks.push_back(hs::stereo::validMaskOf(rig.match(frame)));
    samples.push_back({s, masks.back().count()});
    std::vector<int> counts(256, 0);
    for (auto it = frame.left.begin<uint8_t>(); it != frame.left.end<uint8_t>(); ++it)
      ++counts[*it];
    for (int g = 0; g < 256; ++g) histograms << s << "," << g << "," << counts[g] << "\n";
  }
  const auto result = hs::exposure::evaluateProbe(samples, defaults.threshold_fraction,
                                                  defaults.min_valid_count, {});
  std::vector<hs::exposure::CoverageSample> coverage;
  for (size_t i = 0; i < probe.size(); ++i) coverage.push_back({probe[i], &masks[i]});
  const auto choice = hs::exposure::chooseCoverageSettings(coverage, defaults.n_exposures,
                                                           defaults.min_valid_count);
  std::ofstream limits(options.out + "/fig2_limits.csv");
  limits << "probe_setting,valid_count\n";
  for (const auto& sample : result.samples)
    limits << sample.setting << "," << sample.valid_count.value_or(0) << "\n";
  std::ostringstream json;
  json << "\"fig2\": {\"threshold\": " << result.threshold_count << ", \"limits\": ["
       << result.limits.min << ", " << result.limits.max << "], \"adaptive_settings\": [";
  for (size_t i = 0; i < choice.settings.size(); ++i) json << (i ? ", " : "") << choice.settings[i];
  json << "]}";
  // The decision beside the samples, for the plot.
  std::ofstream(options.out + "/fig2_decision.json") << "{" << json.str() << "}\n";
  return json.str();
}

std::string figureThree(const Options& options) {
  std::ofstream csv(options.out + "/fig3.csv");
  csv << "technique,time_s,commanded_setting,effective_setting,limit_min,limit_max,role,"
         "valid_count\n";
  std::ostringstream json;
  json << "\"fig3\": {";
  int k = 0;
  for (const auto technique : {hs::experiments::ExposureTechnique::kPaper,
                               hs::experiments::ExposureTechnique::kAdaptive}) {
    const std::string& name = hs::experiments::techniqueName(technique);
    hs::experiments::RigOptions rig_options;
    rig_options.scene = options.drive;
    rig_options.camera = options.camera;
    rig_options.scheduler = hs::experiments::schedulerFor(technique, 50.0);
    ExperimentRig rig(rig_options);
    const double end_s = rig.camera().trajectoryDuration();
    std::cerr << "paper_figures: fig3, " << options.drive << " (" << end_s << " s), " << name
              << "\n";
    double valid_sum = 0.0;
    int frames = 0;
    while (rig.camera().nextFrameTime() <= end_s + 1e-9) {
      const auto frame = rig.step();
      const auto n = hs::stereo::validMaskOf(rig.matchAndReport(frame)).count();
      const auto& label = rig.lastLabel();
      csv << name << "," << frame.stamp_s << "," << label.commanded_setting.value_or(NAN) << ","
          << label.effective_setting.value_or(NAN) << "," << label.limits.min << ","
          << label.limits.max << ","
          << (label.role == hs::exposure::FrameRole::kProbe ? "probe" : "cycle") << "," << n
          << "\n";
      valid_sum += n;
      ++frames;
    }
    json << (k++ ? ", " : "") << "\"" << name << "\": {\"frames\": " << frames
         << ", \"mean_valid\": " << std::lround(frames ? valid_sum / frames : 0.0) << "}";
  }
  json << "}";
  return json.str();
}

cv::Mat colourDisparity(const cv::Mat& disparity, double max_disparity) {
  cv::Mat scaled;
  disparity.convertTo(scaled, CV_8UC1, 255.0 / max_disparity);
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_JET);
  coloured.setTo(cv::Scalar(0, 0, 0), ~(disparity == disparity));  // NaN: no match, black
  return coloured;
}

std::string figureFour(const Options& options) {
  const hs::exposure::SchedulerConfig defaults;
  const std::vector<double> bracket =
      hs::exposure::CyclePattern(defaults.pattern, defaults.n_exposures).settings({});
  auto rig = cornerRig(options, fixedScheduler());
  std::cerr << "paper_figures: fig4, one bracket of " << bracket.size() << "\n";
  const hs::stereo::MatcherParams matcher;
  std::vector<hs::stereo::DisparityImage> set;
  std::vector<cv::Mat> images, tiles;
  std::ofstream csv(options.out + "/fig4.csv");
  csv << "image,setting,valid_count,bad2\n";
  cv::Mat truth;
  for (double s : bracket) {
    const auto frame = rig.grabSettled(s);
    set.push_back(rig.match(frame));
    truth = rig.camera().groundTruthDisparity();
    images.push_back(frame.left);
  }
  set.push_back(hs::stereo::mergeByConfidence(set));
  std::ostringstream json;
  json << "\"fig4\": {";
  for (size_t i = 0; i < set.size(); ++i) {
    const bool merged = i == bracket.size();
    const auto quality = hs::stereo::evaluateDisparity(set[i].disparity, truth);
    const std::string label =
        merged ? "merged" : "setting " + std::to_string(std::lround(bracket[i]));
    csv << (merged ? "merged" : "exposure") << "," << (merged ? -1.0 : bracket[i]) << ","
        << quality.valid << "," << quality.bad_rate() << "\n";
    json << (i ? ", " : "") << "\"" << (merged ? std::string("merged") : label)
         << "\": " << quality.valid;
    cv::Mat tile = colourDisparity(set[i].disparity, matcher.maxDisparity());
    if (!merged) {
      cv::Mat grey;
      cv::cvtColor(images[i], grey, cv::COLOR_GRAY2BGR);
      cv::vconcat(grey, tile, tile);
    } else {
      cv::Mat blank(tile.size(), tile.type(), cv::Scalar(255, 255, 255));
      cv::vconcat(blank, tile, tile);
    }
    cv::putText(tile, label + ": " + std::to_string(quality.valid) + " valid",
                cv::Point(10, tile.rows - 15), cv::FONT_HERSHEY_SIMPLEX, 0.9,
                cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
    cv::resize(tile, tile, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    tiles.push_back(tile);
  }
  json << "}";
  cv::Mat montage;
  cv::hconcat(tiles, montage);
  cv::imwrite(options.out + "/fig4_disparity.png", montage);
  return json.str();
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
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
    else if (arg == "--camera")
      options.camera = value();
    else if (arg == "--figures")
      options.figures = split(value());
    else if (arg == "--corner")
      options.corner = value();
    else if (arg == "--drive")
      options.drive = value();
    else
      throw std::invalid_argument("unknown argument " + arg +
                                  " (known: --out --camera --figures --corner --drive)");
  }
  for (const auto& f : options.figures) {
    if (f != "fig2" && f != "fig3" && f != "fig4")
      throw std::invalid_argument("--figures: unknown figure '" + f +
                                  "' (known: fig2, fig3, fig4)");
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    hs::experiments::createOutputDirectory(options.out);
    std::cout << "paper_figures: camera preset " << options.camera << ", corner scene "
              << options.corner << ", drive " << options.drive << ", fig2 sweep " << options.sweep
              << " settings, out " << options.out << "\n";
    std::string json;
    for (const auto& f : options.figures) {
      const std::string part = f == "fig2"   ? figureTwo(options)
                               : f == "fig3" ? figureThree(options)
                                             : figureFour(options);
      json += (json.empty() ? "" : ", ") + part;
    }
    std::cout << "{" << json << "}" << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "paper_figures: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
