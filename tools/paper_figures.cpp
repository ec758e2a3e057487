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
//         and their merge by confidence (fig4_disparity.png, fig4.csv);
//   fig6: run 2's finding: is the shadowed obstacle mapped? Occupied voxels
//         inside its true box (the scene object's), auto against the
//         multi-exposure techniques, mapped out to --fig6-range (the facade
//         behind the carport stands 20-24 m away, beyond the default 15 m);
//         fig6.csv, fig6_top.png;
//   patterns: cycle pattern (ramp, saw-tooth, sine) x nE (3, 5, 7, 9) on one
//         drive: valid disparities per second and map recall (patterns.csv).
// usage: kUsage below (paper_figures --help).
// Prints the settings it used and, as its last line, one JSON object of the
// figures' numbers. tools/plot_figures draws the CSVs.
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/eval/experiment_rig.h"
#include "hdr_stereo/eval/ground_truth_comparison.h"
#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/sim/visible_surfaces.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_noise.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::eval {
namespace {

const char kUsage[] =
    "usage: paper_figures [--out DIR] [--camera realistic|ideal]\n"
    "                     [--figures fig2,fig3,fig4,fig6,patterns] [--corner FILE]\n"
    "                     [--drive SCENE] [--fig6-range M] [--pattern-drive SCENE]";

struct Options {
  std::string out = "results/figures";
  std::string camera = "realistic";
  std::vector<std::string> figures = {"fig2", "fig3", "fig4"};
  std::string corner = std::string(HDR_STEREO_SOURCE_DIR) + "/scenes/corner_lamp.yaml";
  std::string drive = "indoor_outdoor_indoor";
  int sweep = 41;  // fig2's fine sweep over the full range
  std::string obstacle_scene = "shadow_obstacle";
  std::string obstacle = "obstacle";  // the scene object whose box fig6 looks into
  double fig6_range_m = 30.0;
  std::string pattern_drive = "shed_drive";
  double resolution_m = 0.25;  // the paper's vehicle experiments
};

const std::vector<std::string> kFigures = {"fig2", "fig3", "fig4", "fig6", "patterns"};
using Technique = ExposureTechnique;
const std::vector<Technique> kFig3Techniques = {Technique::kPaper, Technique::kAdaptive};
const std::vector<Technique> kFig6Techniques = {Technique::kAuto, Technique::kPaper,
                                                Technique::kFullBracket, Technique::kAdaptive};
const std::vector<exposure::CyclePatternType> kPatterns = {exposure::CyclePatternType::kRampUpDown,
                                                           exposure::CyclePatternType::kSawTooth,
                                                           exposure::CyclePatternType::kSine};
const std::vector<int> kPatternExposures = {3, 5, 7, 9};  // the paper's nE

// How many progress steps (runs) a figure takes.
int stepsOf(const std::string& figure) {
  if (figure == "fig3") return kFig3Techniques.size();
  if (figure == "fig6") return kFig6Techniques.size();
  if (figure == "patterns") return kPatterns.size() * kPatternExposures.size();
  return 1;
}

struct DriveResult {
  std::unique_ptr<mapping::OccupancyMap> map;
  std::vector<Eigen::Vector3d> path;
  double valid_per_s = 0.0;  // valid disparities of all frames per second of the drive
  MapComparison truth;
};

// One drive mapped as drive_experiment maps it (every frame matched,
// reprojected, moved by the true pose and integrated), out to `range_m`.
DriveResult mapDrive(const Options& options, const std::string& scene,
                     const exposure::SchedulerConfig& scheduler, double range_m) {
  RigOptions rig_options;
  rig_options.scene = scene;
  rig_options.camera = options.camera;
  rig_options.scheduler = scheduler;
  ExperimentRig rig(rig_options);
  mapping::OccupancyParams occupancy;
  occupancy.resolution = options.resolution_m;
  mapping::IntegrationParams integration;
  integration.max_range = range_m;
  DriveResult result;
  result.map = std::make_unique<mapping::OccupancyMap>(occupancy, integration);
  const auto model = rig.camera().model();
  const double end_s = rig.camera().trajectoryDuration();
  double valid_sum = 0.0;
  while (rig.camera().nextFrameTime() <= end_s + 1e-9) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    valid_sum += stereo::validMaskOf(disparity).count();
    const Eigen::Isometry3d& pose = *frame.world_from_camera;
    result.path.push_back(pose.translation());
    const cv::Mat points = stereo::reprojectTo3d(disparity.disparity, model);
    mapping::PointCloud cloud;
    cloud.reserve(points.total());
    for (auto it = points.begin<cv::Vec3f>(); it != points.end<cv::Vec3f>(); ++it) {
      cloud.emplace_back((*it)[0], (*it)[1], (*it)[2]);
    }
    // The depth sensor model's input, as drive_experiment and stereo_node give it.
    const auto uncertainty = stereo::pixelUncertainty(
        points, disparity.confidence,
        stereo::measureFrameDepthUncertainty(disparity.disparity, disparity.confidence, model,
                                             rig.matcherParams().window_size));
    result.map->integrate(mapping::transformCloud(cloud, pose), pose.translation().cast<float>(),
                          &uncertainty);
  }
  result.valid_per_s = end_s > 0.0 ? valid_sum / end_s : 0.0;
  // Recall against what a perfect sensor sees within the same range.
  RigOptions probe = rig_options;
  probe.camera = "ideal";  // only its geometry is used, the same in every preset
  ExperimentRig truth_rig(probe);
  sim::VisibleSurfaceOptions truth_options;
  truth_options.resolution_m = options.resolution_m;
  // A mapper without a fixed range (0: the sensor model's own) is judged
  // against the truth's default range.
  if (range_m > 0.0) truth_options.max_range_m = range_m;
  const auto reference = sim::computeVisibleSurfaceVoxels(
      &truth_rig.camera().renderer(), truth_rig.camera().model(), truth_options);
  std::vector<Eigen::Vector3d> centres;
  for (const auto& key : reference.keys) centres.push_back(reference.centre(key));
  result.truth = compareWithReference(result.map->tree(), centres, 1);
  return result;
}

ExperimentRig cornerRig(const Options& options, const exposure::SchedulerConfig& scheduler) {
  RigOptions rig;
  rig.scene = options.corner;
  rig.camera = options.camera;
  rig.scheduler = scheduler;
  return ExperimentRig(rig);
}

exposure::SchedulerConfig fixedScheduler() {
  exposure::SchedulerConfig config;
  config.mode = exposure::ExposureMode::kFixed;
  return config;
}

JsonObject figureTwo(const Options& options, Progress& progress) {
  const exposure::SchedulerConfig defaults;
  auto rig = cornerRig(options, fixedScheduler());
  progress.step("fig2, sweep of " + std::to_string(options.sweep) + " settings");
  std::ofstream sweep(options.out + "/fig2_sweep.csv");
  sweep << "setting,valid_count\n";
  for (double s : exposure::probeSettings(options.sweep)) {
    const auto stats = stereo::computeStatistics(rig.match(rig.grabSettled(s)));
    sweep << s << "," << stats.valid_count << "\n";
  }
  // The probe itself: eight settings, one settled frame each, as the scheduler takes them.
  const std::vector<double> probe = exposure::probeSettings(defaults.probe_settings);
  std::vector<exposure::ProbeSample> samples;
  std::vector<stereo::ValidMask> masks;
  std::ofstream histograms(options.out + "/fig2_histograms.csv");
  histograms << "setting,grey_level,pixels\n";
  for (double s : probe) {
    const auto frame = rig.grabSettled(s);
    masks.push_back(stereo::validMaskOf(rig.match(frame)));
    samples.push_back({s, masks.back().count()});
    std::vector<int> counts(256, 0);
    for (auto it = frame.left.begin<uint8_t>(); it != frame.left.end<uint8_t>(); ++it)
      ++counts[*it];
    for (int g = 0; g < 256; ++g) histograms << s << "," << g << "," << counts[g] << "\n";
  }
  const auto result =
      exposure::evaluateProbe(samples, defaults.threshold_fraction, defaults.min_valid_count, {});
  std::vector<exposure::CoverageSample> coverage;
  for (size_t i = 0; i < probe.size(); ++i) coverage.push_back({probe[i], &masks[i]});
  const auto choice =
      exposure::chooseCoverageSettings(coverage, defaults.n_exposures, defaults.min_valid_count);
  std::ofstream limits(options.out + "/fig2_limits.csv");
  limits << "probe_setting,valid_count\n";
  for (const auto& sample : result.samples)
    limits << sample.setting << "," << sample.valid_count.value_or(0) << "\n";
  JsonObject json;
  json.add("threshold", result.threshold_count)
      .add("limits", std::vector<double>{result.limits.min, result.limits.max})
      .add("adaptive_settings", choice.settings);
  // The decision beside the samples, for the plot.
  std::ofstream(options.out + "/fig2_decision.json")
      << JsonObject().add("fig2", json).str() << "\n";
  return json;
}

JsonObject figureThree(const Options& options, Progress& progress) {
  std::ofstream csv(options.out + "/fig3.csv");
  csv << "technique,time_s,commanded_setting,effective_setting,limit_min,limit_max,role,"
         "valid_count\n";
  JsonObject json;
  for (const auto technique : kFig3Techniques) {
    const std::string& name = techniqueName(technique);
    RigOptions rig_options;
    rig_options.scene = options.drive;
    rig_options.camera = options.camera;
    rig_options.scheduler = schedulerFor(technique, 50.0);
    ExperimentRig rig(rig_options);
    const double end_s = rig.camera().trajectoryDuration();
    std::ostringstream what;
    what << "fig3, " << options.drive << " (" << end_s << " s), " << name;
    progress.step(what.str());
    double valid_sum = 0.0;
    int frames = 0;
    while (rig.camera().nextFrameTime() <= end_s + 1e-9) {
      const auto frame = rig.step();
      const auto n = stereo::validMaskOf(rig.matchAndReport(frame)).count();
      const auto& label = rig.lastLabel();
      csv << name << "," << frame.stamp_s << "," << label.commanded_setting.value_or(NAN) << ","
          << label.effective_setting.value_or(NAN) << "," << label.limits.min << ","
          << label.limits.max << ","
          << (label.role == exposure::FrameRole::kProbe ? "probe" : "cycle") << "," << n << "\n";
      valid_sum += n;
      ++frames;
    }
    json.add(name, JsonObject()
                       .add("frames", frames)
                       .add("mean_valid", std::lround(frames ? valid_sum / frames : 0.0)));
  }
  return json;
}

cv::Mat colourDisparity(const cv::Mat& disparity, double max_disparity) {
  cv::Mat scaled;
  disparity.convertTo(scaled, CV_8UC1, 255.0 / max_disparity);
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_JET);
  coloured.setTo(cv::Scalar(0, 0, 0), ~(disparity == disparity));  // NaN: no match, black
  return coloured;
}

JsonObject figureFour(const Options& options, Progress& progress) {
  const exposure::SchedulerConfig defaults;
  const std::vector<double> bracket =
      exposure::CyclePattern(defaults.pattern, defaults.n_exposures).settings({});
  auto rig = cornerRig(options, fixedScheduler());
  progress.step("fig4, one bracket of " + std::to_string(bracket.size()));
  const stereo::MatcherParams matcher;
  std::vector<stereo::DisparityImage> set;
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
  set.push_back(stereo::mergeByConfidence(set));
  JsonObject json;
  for (size_t i = 0; i < set.size(); ++i) {
    const bool merged = i == bracket.size();
    const auto quality = stereo::evaluateDisparity(set[i].disparity, truth);
    const std::string label =
        merged ? "merged" : "setting " + std::to_string(std::lround(bracket[i]));
    csv << (merged ? "merged" : "exposure") << "," << (merged ? -1.0 : bracket[i]) << ","
        << quality.valid << "," << quality.bad_rate() << "\n";
    json.add(label, quality.valid);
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
  cv::Mat montage;
  cv::hconcat(tiles, montage);
  cv::imwrite(options.out + "/fig4_disparity.png", montage);
  return json;
}

// The axis-aligned box of a scene object's faces (a quad or a box).
Eigen::AlignedBox3d objectBox(const sim::Scene& scene, const std::string& name) {
  Eigen::AlignedBox3d box;
  for (const auto& q : scene.quads) {
    // A box's faces are named after it and the face: "obstacle+x", ...
    const bool face = q.name.size() == name.size() + 2 && q.name.compare(0, name.size(), name) == 0;
    if (q.name != name && !face) continue;
    for (const Eigen::Vector3d& corner :
         {q.origin, Eigen::Vector3d(q.origin + q.edge_u), Eigen::Vector3d(q.origin + q.edge_v),
          Eigen::Vector3d(q.origin + q.edge_u + q.edge_v)}) {
      box.extend(corner);
    }
  }
  if (box.isEmpty()) throw std::invalid_argument("scene " + scene.name + " has no object " + name);
  return box;
}

// Occupied voxels whose centre lies in the box, above the ground's voxel layer.
int occupiedInBox(const octomap::OcTree& tree, const Eigen::AlignedBox3d& box, double resolution) {
  int count = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    if (box.contains(c) && c.z() >= box.min().z() + resolution) ++count;
  }
  return count;
}

JsonObject figureSix(const Options& options, Progress& progress) {
  RigOptions scene_rig;
  scene_rig.scene = options.obstacle_scene;
  scene_rig.camera = "ideal";
  const Eigen::AlignedBox3d box =
      objectBox(ExperimentRig(scene_rig).camera().scene(), options.obstacle);
  std::ofstream csv(options.out + "/fig6.csv");
  csv << "technique,obstacle_voxels,voxel_fill,recall,precision\n";
  JsonObject json;
  json.add("range_m", options.fig6_range_m)
      .add("box", std::vector<double>{box.min().x(), box.min().y(), box.min().z(), box.max().x(),
                                      box.max().y(), box.max().z()});
  std::vector<cv::Mat> views;
  for (const auto technique : kFig6Techniques) {
    const std::string& name = techniqueName(technique);
    progress.step("fig6, " + options.obstacle_scene + " " + name);
    const auto r = mapDrive(options, options.obstacle_scene, schedulerFor(technique, 50.0),
                            options.fig6_range_m);
    const int inside = occupiedInBox(r.map->tree(), box, options.resolution_m);
    const auto fill = r.map->statistics().occupied_voxels;
    csv << name << "," << inside << "," << fill << "," << r.truth.recall << "," << r.truth.precision
        << "\n";
    json.add(name, JsonObject()
                       .add("obstacle_voxels", inside)
                       .add("voxel_fill", fill)
                       .add("recall", r.truth.recall, 4));
    mapping::TopViewOptions view;
    view.path = r.path;
    view.min_z = 0.25;
    view.max_z = 2.5;
    view.pixels_per_m = 20.0;
    view.title = name + ": " + std::to_string(inside) + " obstacle voxels";
    views.push_back(mapping::renderTopView(r.map->tree(), view));
  }
  cv::imwrite(options.out + "/fig6_top.png", mapping::sideBySide(views));
  return json;
}

JsonObject patternTable(const Options& options, Progress& progress) {
  std::ofstream csv(options.out + "/patterns.csv");
  csv << "pattern,n_exposures,valid_per_s,recall,precision,voxel_fill\n";
  JsonObject json;
  json.addText("drive", options.pattern_drive);
  for (const auto type : kPatterns) {
    const std::string name = exposure::cyclePatternName(type);
    JsonObject pattern;
    for (int n : kPatternExposures) {
      progress.step("patterns, " + options.pattern_drive + " " + name + " nE " + std::to_string(n));
      exposure::SchedulerConfig config;  // the default limits mode
      config.pattern = type;
      config.n_exposures = n;
      const auto r =
          mapDrive(options, options.pattern_drive, config, mapping::IntegrationParams().max_range);
      csv << name << "," << n << "," << std::lround(r.valid_per_s) << "," << r.truth.recall << ","
          << r.truth.precision << "," << r.map->statistics().occupied_voxels << "\n";
      pattern.add(std::to_string(n), JsonObject()
                                         .add("valid_per_s", std::lround(r.valid_per_s))
                                         .add("recall", r.truth.recall, 4));
    }
    json.add(name, pattern);
  }
  return json;
}

// The command line, every flag declared once with the option it sets.
CommandLine commandLine(Options* o) {
  CommandLine line("paper_figures", kUsage);
  line.option("--out", &o->out)
      .option("--camera", &o->camera)
      .option("--figures", &o->figures, splitList, joinList)
      .option("--corner", &o->corner)
      .option("--drive", &o->drive)
      .option("--fig6-range", &o->fig6_range_m)
      .option("--pattern-drive", &o->pattern_drive);
  return line;
}

void validate(const Options& options) {
  for (const auto& f : options.figures) {
    if (std::find(kFigures.begin(), kFigures.end(), f) == kFigures.end())
      throw std::invalid_argument("--figures: unknown figure '" + f +
                                  "' (known: fig2, fig3, fig4, fig6, patterns)");
  }
  checkFlag({"--fig6-range", 1.0, 100.0}, options.fig6_range_m, "m");
}

// The tool, on options that validate().
int run(Options& options, const CommandLine& line) {
  std::cout << "paper_figures: " << line.settings() << " (fig2 sweep " << options.sweep
            << " settings, fig6 obstacle '" << options.obstacle << "' of " << options.obstacle_scene
            << ", voxels " << options.resolution_m << " m)" << std::endl;
  createOutputDirectory(options.out);
  int steps = 0;
  for (const auto& f : options.figures) steps += stepsOf(f);
  Progress progress("paper_figures", steps);
  JsonObject json;
  for (const auto& f : options.figures) {
    json.add(f, f == "fig2"   ? figureTwo(options, progress)
                : f == "fig3" ? figureThree(options, progress)
                : f == "fig4" ? figureFour(options, progress)
                : f == "fig6" ? figureSix(options, progress)
                              : patternTable(options, progress));
  }
  std::cout << json.str() << std::endl;
  return 0;
}

}  // namespace
}  // namespace hdr_stereo::eval

int main(int argc, char** argv) {
  using namespace hdr_stereo::eval;
  return runTool("paper_figures", argc, argv, commandLine, validate, run);
}
