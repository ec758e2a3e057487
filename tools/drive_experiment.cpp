// drive_experiment: the paper's moving-camera test (Sec. V-D, Table II, Fig. 7)
// on the six simulated vehicle runs, with the package's own scheduler, matcher
// and mapper (no ROS). For each run and each exposure technique (auto, the best
// fixed exposure, the paper's cycle with limit probing, the full-range bracket,
// the adaptive cycle), every frame is matched,
// reprojected, moved into the world by the ground-truth pose and integrated
// into a log-odds OctoMap. Reports voxel fill (the paper's metric) and, since
// the simulator knows the truth, precision and recall of the occupied voxels
// against the surfaces a perfect sensor would have seen, and the matched
// pixels against the simulator's true disparity (how many a frame has, what
// share of them is wrong): a map's precision falls with more of them even at
// the same share wrong, so the two tell a worse exposure from more data.
// usage: usage() below (drive_experiment --help).
// Where a map is right: precision and recall per range band (< 8, 8-10, 10-12,
// 12-15 m and, past a --max-range over 15 m, 15-M), by the range a voxel was
// first seen at: a map voxel by the range from the camera of the first point
// the mapper took as a hit in it (truth-free), a true voxel by the range the
// perfect sensor first saw it at (sim::VoxelSet::first_range_m).
// Writes DIR/table2.md and DIR/<scene>_top.png (the techniques left to right);
// prints the table and, as its last line, one JSON object {scene: {technique:
// {voxel_fill, precision, recall, valid_per_frame, bad_share, bands: {band:
// {map_voxels, precision, reference_voxels, recall}}}}}; with --auto-targets
// of more than one, auto's also has target (the best's) and by_target
// {target: {voxel_fill, precision, recall}}.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/eval/experiment_rig.h"
#include "hdr_stereo/eval/ground_truth_comparison.h"
#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/sim/visible_surfaces.h"
#include "hdr_stereo/stereo/disparity_noise.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace hdr_stereo::eval {
namespace {

std::string usage() {
  return "usage: drive_experiment [--out DIR] [--camera realistic|ideal] [--scenes a,b,...]\n"
         "                        [--resolution M] [--width W --height H] [--frame-step K]\n"
         "                        [--techniques a,b,...] [--reprobe-drop F] [--start-frames K]\n"
         "                        [--without effect,...] [--seed N] [--max-range M]\n"
         "                        [--truth-range T] [--sensor-model depth|constant]\n"
         "                        [--auto-targets T,...] [--auto-metering "
         "average|centre_weighted]\n"
         "--max-range: the mapper's range and the evaluation's [m] (default the mapper's);\n"
         "--truth-range: the evaluation's alone (default --max-range), e.g. to compare maps\n"
         "of several ranges against the same surfaces;\n"
         "--auto-targets: auto exposure's grey-world targets (fraction of full scale; default\n"
         "0.18): auto is the one whose map has the highest recall, named in the table and\n"
         "JSON (Table II sweeps " +
         std::string(kAutoTargetSweep) +
         ");\n"
         "--without: effects of the camera preset taken back, of " +
         joinList(camera::simCameraEffects());
}

struct Options {
  std::string out = "results/drives";
  std::vector<std::string> scenes = {"shed_drive",        "shadow_obstacle",
                                     "loading_dock",      "indoor_outdoor_indoor",
                                     "industrial_street", "underpass"};
  double resolution_m = 0.25;        // the paper's vehicle experiments
  std::string camera = "realistic";  // simulated camera preset: realistic or ideal
  std::vector<std::string> without;  // effects of the preset taken back (simCameraEffects)
  // The camera's noise: another seed, other noise draws on the same run
  // (every technique alike), to tell a rule's gain from the noise's.
  int seed = 1;
  int width = 640;
  int height = 480;
  int frame_step = 1;  // integrate every k-th frame (the exposure loop still sees every frame)
  std::vector<ExposureTechnique> techniques =
      parseTechniques("auto,fixed,paper,full_bracket,adaptive");
  double reprobe_drop = -1.0;  // >= 0: the adaptive scheduler's, else its default
  // Frames of the trajectory skipped before the first one the scheduler sees:
  // shifts every probe and set against the scene (each technique alike), to
  // tell a rule's gain from its timing's.
  int start_frames = 0;
  // The mapper's range (points farther are not hits) and the ground truth's
  // (surfaces farther are not "seen") [m]; truth_range_m <= 0: max_range_m, or
  // the ground truth's own default when the mapper has no fixed range (0).
  double max_range_m = mapping::IntegrationParams().max_range;
  double truth_range_m = 0.0;
  double truthRange() const {
    if (truth_range_m > 0.0) return truth_range_m;
    return max_range_m > 0.0 ? max_range_m : sim::VisibleSurfaceOptions().max_range_m;
  }
  // The mapper's sensor model (depth: the default, from each frame's measured
  // depth uncertainty; constant: octomap_server's).
  std::string sensor_model = "depth";
  // Auto exposure at each target, the one with the highest recall reported (one: that one).
  std::vector<double> auto_targets = {exposure::SchedulerConfig().auto_target};
  std::string auto_metering = "average";
};

// Upper edges of the range bands [m] (the last band is open above): where the
// rig's depth error (f B = 120 px m) passes one and two voxels lies in 10-15 m.
const std::vector<double> kBandEdges = {8.0, 10.0, 12.0, 15.0};

// The band names: "<8", "8-10", "10-12", "12-15" and, for a range over the
// last edge, "15-M" (M the range, rounded).
std::vector<std::string> bandNames(double range_m) {
  auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  std::vector<std::string> names = {"<" + text(kBandEdges.front())};
  for (size_t i = 1; i < kBandEdges.size(); ++i) {
    names.push_back(text(kBandEdges[i - 1]) + "-" + text(kBandEdges[i]));
  }
  if (range_m > kBandEdges.back()) {
    names.push_back(text(kBandEdges.back()) + "-" + text(std::round(range_m)));
  }
  return names;
}

// The band of a voxel first seen at `range_m`, of `bands` bands (a voxel past
// the last edge is in the last band: a true voxel whose centre lies just
// beyond the range, say).
size_t bandOf(double range_m, size_t bands) {
  size_t band = 0;
  while (band < kBandEdges.size() && range_m >= kBandEdges[band]) ++band;
  return std::min(band, bands - 1);
}

// Voxel -> the range [m] from the camera of the first point that fell into it.
using FirstSeen = std::unordered_map<mapping::PackedKey, float>;

// A map's precision and recall in one range band.
struct BandComparison {
  size_t map_voxels = 0, reference_voxels = 0;
  double precision = 1.0, recall = 1.0;
};

// Per band: the precision of the map's voxels first seen in it (against every
// true voxel, so that one across a band edge still counts; of the voxels
// within the truth's reach) and the recall of the true voxels the perfect
// sensor first saw in it (against every map voxel).
std::vector<BandComparison> compareByBand(const octomap::OcTree& tree, const FirstSeen& map_seen,
                                          const FirstSeen& reference_seen, size_t bands,
                                          int tolerance_voxels, const ReferenceReach& reach) {
  const std::vector<mapping::PackedKey> map = mapping::occupiedVoxelKeys(tree);
  const std::vector<mapping::PackedKey> judged =
      voxelsWithinReach(tree, map, reach, tolerance_voxels);
  std::vector<mapping::PackedKey> reference;
  reference.reserve(reference_seen.size());
  for (const auto& entry : reference_seen) reference.push_back(entry.first);
  auto split = [&](const std::vector<mapping::PackedKey>& keys, const FirstSeen& seen) {
    std::vector<std::vector<mapping::PackedKey>> by_band(bands);
    for (const auto packed : keys) {
      const auto it = seen.find(packed);
      const double range = it == seen.end() ? std::numeric_limits<double>::infinity() : it->second;
      by_band[bandOf(range, bands)].push_back(packed);
    }
    return by_band;
  };
  const auto map_bands = split(judged, map_seen);
  const auto reference_bands = split(reference, reference_seen);
  std::vector<BandComparison> result(bands);
  for (size_t b = 0; b < bands; ++b) {
    const auto precision = compareVoxels(map_bands[b], reference, tolerance_voxels);
    const auto recall = compareVoxels(map, reference_bands[b], tolerance_voxels);
    result[b].map_voxels = precision.map_voxels;
    result[b].precision = precision.precision;
    result[b].reference_voxels = recall.reference_voxels;
    result[b].recall = recall.recall;
  }
  return result;
}

// The paper's Table II (real runs): distance, voxel fill auto, multi-exposure.
struct PaperRun {
  const char* scene;
  double distance_m;
  int auto_fill;
  int multi_fill;
};
const PaperRun kPaper[] = {
    {"shed_drive", 13.1, 2703, 3057},        {"shadow_obstacle", 4.2, 2235, 1887},
    {"loading_dock", 16.9, 1212, 1918},      {"indoor_outdoor_indoor", 24.2, 2198, 3027},
    {"industrial_street", 53.4, 1753, 2997}, {"underpass", 38.4, 1763, 4273}};

struct RunResult {
  uint64_t voxel_fill = 0;
  MapComparison truth;
  std::vector<BandComparison> bands;
  // Matched pixels over all frames: valid, valid where the truth is known, of those wrong.
  uint64_t valid_pixels = 0, known_pixels = 0, bad_pixels = 0;
  int frames = 0;
  int frames_eyes_apart = 0;  // taken with the eyes at different exposures: not matched
  // The mapper's max range summed over the integrated clouds (the depth model's varies) [m].
  double max_range_sum_m = 0.0;
  int integrated_clouds = 0;
  double meanMaxRange() const {
    return integrated_clouds ? max_range_sum_m / integrated_clouds : 0.0;
  }
  double validPerFrame() const { return frames ? static_cast<double>(valid_pixels) / frames : 0.0; }
  double badShare() const {
    return known_pixels ? static_cast<double>(bad_pixels) / static_cast<double>(known_pixels) : 0.0;
  }
  cv::Mat top_view;
};

// The run's camera as every technique's rig sees it (the scheduler left to the caller).
RigOptions cameraOf(const Options& options, const std::string& scene) {
  RigOptions rig_options;
  rig_options.scene = scene;
  rig_options.camera = options.camera;
  rig_options.without = options.without;
  rig_options.seed = static_cast<uint64_t>(options.seed);
  rig_options.width = options.width;
  rig_options.height = options.height;
  return rig_options;
}

// The best fixed exposure for a run, as one would set it by hand: of
// kFixedCandidates settings over the full range, the one with the most valid
// disparities summed over kFixedPoints points of the trajectory.
constexpr int kFixedCandidates = 11;
// A mapped voxel this many voxels from a true one counts as right (and a true one as found).
constexpr int kToleranceVoxels = 1;
// A valid disparity further than this from the true one is wrong [pixels]
// (the matcher's sub-pixel error is well under it).
constexpr double kBadDisparityPx = 1.0;
constexpr int kFixedPoints = 5;
double bestFixedSetting(const Options& options, const std::string& scene) {
  ExperimentRig rig(cameraOf(options, scene));
  const std::vector<double> candidates = evenSettings(kFixedCandidates);
  std::vector<double> totals(candidates.size(), 0.0);
  const double end_s = rig.camera().trajectoryDuration();
  for (int p = 0; p < kFixedPoints; ++p) {
    const double t = end_s * p / kFixedPoints;
    const double now = rig.camera().nextFrameTime();
    if (t > now) {
      rig.camera().skipFrames(static_cast<uint64_t>((t - now) / rig.camera().framePeriod()));
    }
    for (size_t i = 0; i < candidates.size(); ++i) {
      totals[i] += stereo::computeStatistics(rig.match(rig.grabSettled(candidates[i]))).valid_count;
    }
  }
  return candidates[std::max_element(totals.begin(), totals.end()) - totals.begin()];
}

RunResult runDrive(const Options& options, const std::string& scene, ExposureTechnique technique,
                   double fixed_setting, const sim::VoxelSet& reference, double auto_target) {
  RigOptions rig_options = cameraOf(options, scene);
  rig_options.scheduler = schedulerFor(technique, fixed_setting);
  rig_options.scheduler.auto_target = auto_target;
  rig_options.scheduler.auto_metering = parseAutoMetering(options.auto_metering);
  if (options.reprobe_drop >= 0.0) rig_options.scheduler.reprobe_drop = options.reprobe_drop;
  ExperimentRig rig(rig_options);

  rig.camera().skipFrames(static_cast<uint64_t>(options.start_frames));
  mapping::OccupancyParams occupancy;
  occupancy.resolution = options.resolution_m;
  mapping::IntegrationParams integration;
  integration.max_range = options.max_range_m;
  integration.sensor_model = mapping::parseSensorModel(options.sensor_model);
  mapping::OccupancyMap map(occupancy, integration);
  const auto model = rig.camera().model();
  const double end_s = rig.camera().trajectoryDuration();
  std::vector<Eigen::Vector3d> path;
  FirstSeen first_seen;
  const double min_range_sq = integration.min_range * integration.min_range;
  // Points beyond the range are no hits (a mapper without a fixed range: the truth's).
  const double max_range_sq =
      std::pow(options.max_range_m > 0.0 ? options.max_range_m : options.truthRange(), 2);
  RunResult result;
  for (uint64_t k = 0; rig.camera().nextFrameTime() <= end_s + 1e-9; ++k) {
    const auto frame = rig.step();
    // As stereo_node: a frame with its eyes apart is not matched, nor mapped.
    if (rig.lastExposure().transition == exposure::ExposureTransition::kEyesApart) {
      ++result.frames;
      ++result.frames_eyes_apart;
      path.push_back(frame.world_from_camera->translation());
      continue;
    }
    const auto disparity = rig.matchAndReport(frame);
    if (const auto probe = rig.scheduler().takeProbeResult()) {
      std::cerr << "drive_experiment: " << scene << " " << techniqueName(technique) << " probe at "
                << frame.stamp_s << " s: " << probe->status << "\n";
    }
    const auto quality = stereo::evaluateDisparity(
        disparity.disparity, rig.camera().groundTruthDisparity(), kBadDisparityPx);
    result.valid_pixels += static_cast<uint64_t>(quality.valid);
    result.known_pixels += static_cast<uint64_t>(quality.valid_known);
    result.bad_pixels += static_cast<uint64_t>(quality.bad);
    ++result.frames;
    const Eigen::Isometry3d& pose = *frame.world_from_camera;
    path.push_back(pose.translation());
    if (k % options.frame_step != 0) continue;
    const cv::Mat points = stereo::reprojectTo3d(disparity.disparity, model);
    mapping::PointCloud cloud;
    cloud.reserve(points.total());
    for (auto it = points.begin<cv::Vec3f>(); it != points.end<cv::Vec3f>(); ++it) {
      cloud.emplace_back((*it)[0], (*it)[1], (*it)[2]);
    }
    const auto uncertainty = stereo::pixelUncertainty(
        points, disparity.confidence,
        stereo::measureFrameDepthUncertainty(disparity.disparity, disparity.confidence, model,
                                             rig.matcherParams().window_size));
    const mapping::PointCloud world = mapping::transformCloud(cloud, pose);
    // The range each voxel is first hit from (points the mapper takes as hits:
    // with the depth model, those within half a voxel of range sigma).
    const bool depth_model = integration.sensor_model == mapping::SensorModel::kDepth;
    const double sigma_limit = mapping::reliableRangeSigma(options.resolution_m);
    octomap::OcTreeKey key;
    for (size_t i = 0; i < cloud.size(); ++i) {
      const double range_sq = cloud[i].squaredNorm();
      if (!(range_sq >= min_range_sq && range_sq <= max_range_sq)) continue;
      if (depth_model && !(uncertainty[i].range_sigma_m <= sigma_limit)) continue;
      if (map.tree().coordToKeyChecked(world[i].x(), world[i].y(), world[i].z(), key)) {
        first_seen.try_emplace(mapping::packKey(key), static_cast<float>(std::sqrt(range_sq)));
      }
    }
    const auto integrated = map.integrate(world, pose.translation().cast<float>(), &uncertainty);
    result.max_range_sum_m += integrated.max_range_m;
    ++result.integrated_clouds;
  }

  std::cerr << "drive_experiment: " << scene << " " << techniqueName(technique) << ": "
            << result.frames_eyes_apart << " of " << result.frames
            << " frames with the eyes apart (not matched)\n";
  if (technique == ExposureTechnique::kAdaptive) {
    std::cerr << "drive_experiment: " << scene << " adaptive: " << rig.scheduler().reprobesOnDrop()
              << " probes on a drop of N\n";
  }
  result.voxel_fill = map.statistics().occupied_voxels;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& key : reference.keys) centres.push_back(reference.centre(key));
  // The truth holds the surfaces seen within its range of the path: a voxel
  // farther than that from every pose (hit from beyond the truth's range) is
  // not judged, neither right nor wrong, and counted apart.
  const ReferenceReach reach{path, options.truthRange()};
  result.truth = compareWithReference(map.tree(), centres, kToleranceVoxels, reach);
  FirstSeen reference_seen;
  octomap::OcTreeKey key;
  for (size_t i = 0; i < centres.size(); ++i) {
    const auto& c = centres[i];
    if (map.tree().coordToKeyChecked(c.x(), c.y(), c.z(), key)) {
      reference_seen.try_emplace(mapping::packKey(key), reference.first_range_m[i]);
    }
  }
  result.bands = compareByBand(map.tree(), first_seen, reference_seen,
                               bandNames(options.truthRange()).size(), kToleranceVoxels, reach);
  mapping::TopViewOptions view;
  view.path = path;
  view.min_z = 0.25;
  view.max_z = 2.5;
  view.pixels_per_m = 20.0;
  std::ostringstream title;
  title << scene << " " << techniqueName(technique) << ": " << result.voxel_fill << " voxels";
  view.title = title.str();
  view.truth = centres;
  view.truth_tolerance_voxels = kToleranceVoxels;
  result.top_view = mapping::renderTopView(map.tree(), view);
  return result;
}

// The command line, every flag declared once with the option it sets.
CommandLine commandLine(Options* o) {
  CommandLine line("drive_experiment", usage());
  line.option("--out", &o->out)
      .option("--camera", &o->camera)
      .option("--scenes", &o->scenes, splitList, joinList)
      .option("--resolution", &o->resolution_m)
      .option("--width", &o->width)
      .option("--height", &o->height)
      .option("--frame-step", &o->frame_step)
      .option("--techniques", &o->techniques, parseTechniques, techniqueNames)
      .option("--reprobe-drop", &o->reprobe_drop)
      .option("--start-frames", &o->start_frames)
      .option("--without", &o->without, splitList, joinList)
      .option("--seed", &o->seed)
      .option("--max-range", &o->max_range_m)
      .option("--truth-range", &o->truth_range_m)
      .option("--sensor-model", &o->sensor_model)
      .option("--auto-targets", &o->auto_targets, parseAutoTargets, autoTargetNames)
      .option("--auto-metering", &o->auto_metering);
  return line;
}

void validate(const Options& options) {
  if (options.start_frames < 0) throw std::invalid_argument("--start-frames must be >= 0");
  if (options.seed < 0) throw std::invalid_argument("--seed must be >= 0");
  mapping::parseSensorModel(options.sensor_model);  // an unknown name fails here
  camera::parseSimCameraPreset(options.camera);     // and an unknown preset
  parseAutoMetering(options.auto_metering);         // and an unknown metering
  {
    mapping::OccupancyParams check;  // the mapper's own resolution check
    check.resolution = options.resolution_m;
    const std::string problem = check.validate();
    if (!problem.empty()) throw std::invalid_argument("--resolution: " + problem);
  }
  if (options.width <= 0 || options.height <= 0) {
    throw std::invalid_argument("--width " + std::to_string(options.width) + " --height " +
                                std::to_string(options.height) + " must be > 0 pixels");
  }
  {
    mapping::IntegrationParams check;  // the mapper's own range check
    check.max_range = options.max_range_m;
    const std::string problem = check.validate();
    if (!problem.empty()) throw std::invalid_argument("--max-range: " + problem);
  }
  if (options.truth_range_m < 0.0) {
    throw std::invalid_argument("--truth-range " + std::to_string(options.truth_range_m) +
                                " must be > 0 (or 0: --max-range)");
  }
  {
    camera::SimStereoCameraOptions check;  // unknown effect names fail here, not mid-run
    for (const auto& effect : options.without) camera::withoutSimCameraEffect(effect, &check);
  }
}

// The tool, on options that validate().
int run(Options& options, const CommandLine& line) {
  options.frame_step = std::max(1, options.frame_step);
  std::cout << "drive_experiment: " << line.settings() << std::endl;
  createOutputDirectory(options.out);
  Progress progress("drive_experiment", options.scenes.size() * options.techniques.size());
  std::ostringstream table;
  JsonObject json;
  // The settings as the runs use them (runDrive's mapper, the truth's range).
  mapping::IntegrationParams integration;
  integration.max_range = options.max_range_m;
  const exposure::SchedulerConfig scheduler;
  std::ostringstream map_range;
  map_range << std::fixed << std::setprecision(2);
  if (options.sensor_model == "constant") {
    map_range << integration.constantModelMaxRange() << " m";
  } else {
    if (options.max_range_m > 0.0) map_range << options.max_range_m << " m or less (";
    map_range << "where a point's range sigma reaches half a voxel; mean per run: max_range_m "
                 "in the JSON"
              << (options.max_range_m > 0.0 ? ")" : "");
  }
  table << std::fixed << std::setprecision(2)
        << "# Table II on the simulator: every exposure technique\n\n"
        << "Camera preset " << options.camera
        << (options.without.empty() ? "" : " without " + joinList(options.without))
        << (options.seed == 1 ? "" : ", noise seed " + std::to_string(options.seed)) << ", "
        << options.width << "x" << options.height << ", voxels " << options.resolution_m
        << " m, hit threshold " << integration.hit_threshold << ", sensor model "
        << options.sensor_model << ", map range " << map_range.str() << ", every "
        << options.frame_step
        << ". frame integrated; precision/recall against the surfaces a perfect sensor sees"
           " within "
        << options.truthRange() << " m (tolerance " << kToleranceVoxels
        << " voxel; precision of the map voxels within that range of the path, the others, hit"
           " from farther, are beyond_truth_voxels in the JSON). auto: grey world at target "
        << autoTargetNames(options.auto_targets)
        << (options.auto_targets.size() > 1 ? " (the one with the highest recall)" : "") << ", "
        << options.auto_metering << " metering; fixed: the best of " << kFixedCandidates
        << " settings at " << kFixedPoints
        << " points of the run; paper: the cycle with limit probing; full_bracket: "
        << scheduler.n_exposures
        << " settings over the full range; adaptive: coverage-chosen settings, probes without"
           " dead time. Matched pixels: valid disparities per frame, and the share of them more "
           "than "
        << kBadDisparityPx << " px from the true disparity.\n\n"
        << "| Run | Scene | Distance (m) | Technique | Voxel fill | Recall | Precision |"
           " Valid per frame | Wrong (%) | Paper voxel fill auto / multi |\n"
        << "|---|---|---|---|---|---|---|---|---|---|\n";
  // The same runs per range band (by the voxel's distance from the trajectory).
  const std::vector<std::string> band_names = bandNames(options.truthRange());
  std::ostringstream band_table;
  band_table << std::fixed
             << "\nPer range band (the range a voxel was first seen at, m): precision /"
                " recall (map voxels in the band)\n\n| Run | Scene | Technique |";
  for (const auto& b : band_names) band_table << " " << b << " m |";
  band_table << "\n|---|---|---|";
  for (size_t b = 0; b < band_names.size(); ++b) band_table << "---|";
  band_table << "\n";
  int run = 0;
  for (const auto& scene : options.scenes) {
    ++run;
    RigOptions probe;
    probe.scene = scene;
    probe.camera = "ideal";  // only its geometry is used, the same in every preset
    probe.width = options.width;
    probe.height = options.height;
    ExperimentRig truth_rig(probe);
    sim::VisibleSurfaceOptions truth_options;
    truth_options.resolution_m = options.resolution_m;
    truth_options.max_range_m = options.truthRange();
    const auto reference = sim::computeVisibleSurfaceVoxels(
        &truth_rig.camera().renderer(), truth_rig.camera().model(), truth_options);
    const double distance = truth_rig.camera().scene().trajectory.length();
    std::string paper = "-";
    for (const auto& p : kPaper) {
      if (scene == p.scene)
        paper = std::to_string(p.auto_fill) + " / " + std::to_string(p.multi_fill);
    }

    std::vector<cv::Mat> views;
    JsonObject scene_json;
    for (size_t k = 0; k < options.techniques.size(); ++k) {
      const auto technique = options.techniques[k];
      const double fixed =
          technique == ExposureTechnique::kFixed ? bestFixedSetting(options, scene) : 50.0;
      const std::string& name = techniqueName(technique);
      progress.step("run " + std::to_string(run) + " " + scene + ", " + name);
      // Auto: at each target, the map with the highest recall.
      const std::vector<double> targets = technique == ExposureTechnique::kAuto
                                              ? options.auto_targets
                                              : std::vector<double>{options.auto_targets[0]};
      std::optional<RunResult> best;
      double best_target = targets.front();
      JsonObject by_target;
      for (double target : targets) {
        RunResult r = runDrive(options, scene, technique, fixed, reference, target);
        by_target.add(autoTargetNames({target}), JsonObject()
                                                     .add("voxel_fill", r.voxel_fill)
                                                     .add("precision", r.truth.precision, 4)
                                                     .add("recall", r.truth.recall, 4));
        if (!best || r.truth.recall > best->truth.recall) {
          best = std::move(r);
          best_target = target;
        }
      }
      const RunResult& r = *best;
      const bool swept = technique == ExposureTechnique::kAuto && targets.size() > 1;
      table << "| " << run << " | " << scene << " | " << std::setprecision(1) << distance << " | "
            << name
            << (technique == ExposureTechnique::kFixed
                    ? " (" + std::to_string(static_cast<int>(std::lround(fixed))) + ")"
                    : std::string())
            << (swept ? " (target " + autoTargetNames({best_target}) + ")" : std::string()) << " | "
            << r.voxel_fill << " | " << std::setprecision(2) << r.truth.recall << " | "
            << r.truth.precision << " | " << std::setprecision(0) << r.validPerFrame() << " | "
            << std::setprecision(1) << 100.0 * r.badShare() << " | " << paper << " |\n";
      JsonObject bands_json;
      band_table << "| " << run << " | " << scene << " | " << name;
      for (size_t b = 0; b < r.bands.size(); ++b) {
        const auto& band = r.bands[b];
        bands_json.add(band_names[b], JsonObject()
                                          .add("map_voxels", band.map_voxels)
                                          .add("precision", band.precision, 4)
                                          .add("reference_voxels", band.reference_voxels)
                                          .add("recall", band.recall, 4));
        band_table << " | " << std::setprecision(2) << band.precision << " / " << band.recall
                   << " (" << band.map_voxels << ")";
      }
      band_table << " |\n";
      JsonObject technique_json;
      technique_json.add("voxel_fill", r.voxel_fill)
          .add("precision", r.truth.precision, 4)
          .add("recall", r.truth.recall, 4)
          .add("beyond_truth_voxels", r.truth.beyond_reach_voxels)
          .add("valid_per_frame", std::llround(r.validPerFrame()))
          .add("bad_share", r.badShare(), 4)
          .add("max_range_m", r.meanMaxRange(), 2)
          .add("bands", bands_json);
      if (swept) technique_json.add("target", best_target).add("by_target", by_target);
      scene_json.add(name, technique_json);
      views.push_back(r.top_view);
    }
    json.add(scene, scene_json);
    if (!views.empty()) {
      cv::imwrite(options.out + "/" + scene + "_top.png", mapping::sideBySide(views));
    }
  }
  table << band_table.str();
  std::ofstream(options.out + "/table2.md") << table.str();
  std::cout << table.str() << "\nWritten to " << options.out << "/\n";
  // Last line: per scene, per technique, the map's numbers as one JSON object.
  std::cout << json.str() << std::endl;
  return 0;
}

}  // namespace
}  // namespace hdr_stereo::eval

int main(int argc, char** argv) {
  using namespace hdr_stereo::eval;
  return runTool("drive_experiment", argc, argv, commandLine, validate, run);
}
