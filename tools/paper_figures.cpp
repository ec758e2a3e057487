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
// usage: paper_figures [--out DIR] [--camera realistic|ideal]
//                      [--figures fig2,fig3,fig4,fig6,patterns] [--corner FILE]
//                      [--drive SCENE] [--fig6-range M] [--pattern-drive SCENE]
// Prints the settings it used and, as its last line, one JSON object of the
// figures' numbers. scripts/plot_figures draws the CSVs.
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

#include "experiment_rig.h"
#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/mapping/ground_truth_comparison.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/sim/visible_surfaces.h"
#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"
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
  std::string obstacle_scene = "shadow_obstacle";
  std::string obstacle = "obstacle";  // the scene object whose box fig6 looks into
  double fig6_range_m = 30.0;
  std::string pattern_drive = "shed_drive";
  double resolution_m = 0.25;  // the paper's vehicle experiments
};

const std::vector<std::string> kFigures = {"fig2", "fig3", "fig4", "fig6", "patterns"};

struct DriveResult {
  std::unique_ptr<hs::mapping::OccupancyMap> map;
  std::vector<Eigen::Vector3d> path;
  double valid_per_s = 0.0;  // valid disparities of all frames per second of the drive
  hs::mapping::MapComparison truth;
};

// One drive mapped as drive_experiment maps it (every frame matched,
// reprojected, moved by the true pose and integrated), out to `range_m`.
DriveResult mapDrive(const Options& options, const std::string& scene,
                     const hs::exposure::SchedulerConfig& scheduler, double range_m) {
  hs::experiments::RigOptions rig_options;
  rig_options.scene = scene;
  rig_options.camera = options.camera;
  rig_options.scheduler = scheduler;
  ExperimentRig rig(rig_options);
  hs::mapping::OccupancyParams occupancy;
  occupancy.resolution = options.resolution_m;
  hs::mapping::IntegrationParams integration;
  integration.max_range = range_m;
  DriveResult result;
  result.map = std::make_unique<hs::mapping::OccupancyMap>(occupancy, integration);
  const auto model = rig.camera().model();
  const double end_s = rig.camera().trajectoryDuration();
  double valid_sum = 0.0;
  while (rig.camera().nextFrameTime() <= end_s + 1e-9) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    valid_sum += hs::stereo::validMaskOf(disparity).count();
    const Eigen::Isometry3d& pose = *frame.world_from_camera;
    result.path.push_back(pose.translation());
    const cv::Mat points = hs::stereo::reprojectTo3d(disparity.disparity, model);
    hs::mapping::PointCloud cloud;
    cloud.reserve(points.total());
    for (auto it = points.begin<cv::Vec3f>(); it != points.end<cv::Vec3f>(); ++it) {
      cloud.emplace_back((*it)[0], (*it)[1], (*it)[2]);
    }
    result.map->integrate(hs::mapping::transformCloud(cloud, pose),
                          pose.translation().cast<float>());
  }
  result.valid_per_s = end_s > 0.0 ? valid_sum / end_s : 0.0;
  // Recall against what a perfect sensor sees within the same range.
  hs::experiments::RigOptions probe = rig_options;
  probe.camera = "ideal";  // only its geometry is used, the same in every preset
  ExperimentRig truth_rig(probe);
  hs::sim::VisibleSurfaceOptions truth_options;
  truth_options.resolution_m = options.resolution_m;
  truth_options.max_range_m = range_m;
  const auto reference = hs::sim::computeVisibleSurfaceVoxels(
      &truth_rig.camera().renderer(), truth_rig.camera().model(), truth_options);
  std::vector<Eigen::Vector3d> centres;
  for (const auto& key : reference.keys) centres.push_back(reference.centre(key));
  result.truth = hs::mapping::compareWithReference(result.map->tree(), centres, 1);
  return result;
}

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

// The axis-aligned box of a scene object's faces (a quad or a box).
Eigen::AlignedBox3d objectBox(const hs::sim::Scene& scene, const std::string& name) {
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

std::string figureSix(const Options& options) {
  using hs::experiments::ExposureTechnique;
  hs::experiments::RigOptions scene_rig;
  scene_rig.scene = options.obstacle_scene;
  scene_rig.camera = "ideal";
  const Eigen::AlignedBox3d box =
      objectBox(ExperimentRig(scene_rig).camera().scene(), options.obstacle);
  std::ofstream csv(options.out + "/fig6.csv");
  csv << "technique,obstacle_voxels,voxel_fill,recall,precision\n";
  std::ostringstream json;
  json << "\"fig6\": {\"range_m\": " << options.fig6_range_m << ", \"box\": [" << box.min().x()
       << ", " << box.min().y() << ", " << box.min().z() << ", " << box.max().x() << ", "
       << box.max().y() << ", " << box.max().z() << "]";
  std::vector<cv::Mat> views;
  for (const auto technique : {ExposureTechnique::kAuto, ExposureTechnique::kPaper,
                               ExposureTechnique::kFullBracket, ExposureTechnique::kAdaptive}) {
    const std::string& name = hs::experiments::techniqueName(technique);
    std::cerr << "paper_figures: fig6, " << options.obstacle_scene << " " << name << "\n";
    const auto r = mapDrive(options, options.obstacle_scene,
                            hs::experiments::schedulerFor(technique, 50.0), options.fig6_range_m);
    const int inside = occupiedInBox(r.map->tree(), box, options.resolution_m);
    const auto fill = r.map->statistics().occupied_voxels;
    csv << name << "," << inside << "," << fill << "," << r.truth.recall << "," << r.truth.precision
        << "\n";
    json << ", \"" << name << "\": {\"obstacle_voxels\": " << inside << ", \"voxel_fill\": " << fill
         << ", \"recall\": " << std::setprecision(4) << r.truth.recall << std::setprecision(6)
         << "}";
    hs::mapping::TopViewOptions view;
    view.path = r.path;
    view.min_z = 0.25;
    view.max_z = 2.5;
    view.pixels_per_m = 20.0;
    view.title = name + ": " + std::to_string(inside) + " obstacle voxels";
    views.push_back(hs::mapping::renderTopView(r.map->tree(), view));
  }
  json << "}";
  cv::imwrite(options.out + "/fig6_top.png", hs::mapping::sideBySide(views));
  return json.str();
}

std::string patternTable(const Options& options) {
  std::ofstream csv(options.out + "/patterns.csv");
  csv << "pattern,n_exposures,valid_per_s,recall,precision,voxel_fill\n";
  std::ostringstream json;
  json << "\"patterns\": {\"drive\": \"" << options.pattern_drive << "\"";
  for (const auto type :
       {hs::exposure::CyclePatternType::kRampUpDown, hs::exposure::CyclePatternType::kSawTooth,
        hs::exposure::CyclePatternType::kSine}) {
    const std::string name = hs::exposure::cyclePatternName(type);
    json << ", \"" << name << "\": {";
    for (int n : {3, 5, 7, 9}) {
      std::cerr << "paper_figures: patterns, " << options.pattern_drive << " " << name << " nE "
                << n << "\n";
      hs::exposure::SchedulerConfig config;  // the default limits mode
      config.pattern = type;
      config.n_exposures = n;
      const auto r = mapDrive(options, options.pattern_drive, config,
                              hs::mapping::IntegrationParams().max_range);
      csv << name << "," << n << "," << std::lround(r.valid_per_s) << "," << r.truth.recall << ","
          << r.truth.precision << "," << r.map->statistics().occupied_voxels << "\n";
      json << (n == 3 ? "" : ", ") << "\"" << n
           << "\": {\"valid_per_s\": " << std::lround(r.valid_per_s)
           << ", \"recall\": " << std::setprecision(4) << r.truth.recall << std::setprecision(6)
           << "}";
    }
    json << "}";
  }
  json << "}";
  return json.str();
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
      options.figures = hs::experiments::splitList(value());
    else if (arg == "--corner")
      options.corner = value();
    else if (arg == "--drive")
      options.drive = value();
    else if (arg == "--fig6-range")
      options.fig6_range_m = std::stod(value());
    else if (arg == "--pattern-drive")
      options.pattern_drive = value();
    else
      throw std::invalid_argument("unknown argument " + arg +
                                  " (known: --out --camera --figures --corner --drive"
                                  " --fig6-range --pattern-drive)");
  }
  for (const auto& f : options.figures) {
    if (std::find(kFigures.begin(), kFigures.end(), f) == kFigures.end())
      throw std::invalid_argument("--figures: unknown figure '" + f +
                                  "' (known: fig2, fig3, fig4, fig6, patterns)");
  }
  if (!(options.fig6_range_m >= 1.0 && options.fig6_range_m <= 100.0)) {
    throw std::invalid_argument("--fig6-range " + std::to_string(options.fig6_range_m) +
                                " is outside [1, 100] m");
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
                               : f == "fig4" ? figureFour(options)
                               : f == "fig6" ? figureSix(options)
                                             : patternTable(options);
      json += (json.empty() ? "" : ", ") + part;
    }
    std::cout << "{" << json << "}" << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "paper_figures: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
