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
// Writes DIR/table2.md and DIR/<scene>_top.png (the techniques left to right);
// prints the table and, as its last line, one JSON object {scene: {technique:
// {voxel_fill, precision, recall, valid_per_frame, bad_share}}}.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment_cli.h"
#include "experiment_rig.h"
#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/mapping/ground_truth_comparison.h"
#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/sim/visible_surfaces.h"
#include "hdr_stereo/stereo/disparity_quality.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace hs = hdr_stereo;

namespace {

std::string usage() {
  return "usage: drive_experiment [--out DIR] [--camera realistic|ideal] [--scenes a,b,...]\n"
         "                        [--resolution M] [--width W --height H] [--frame-step K]\n"
         "                        [--techniques a,b,...] [--reprobe-drop F] [--start-frames K]\n"
         "                        [--without effect,...] [--seed N]\n"
         "--without: effects of the camera preset taken back, of " +
         hs::experiments::joinList(hs::camera::simCameraEffects());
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
  std::vector<hs::experiments::ExposureTechnique> techniques =
      hs::experiments::parseTechniques("auto,fixed,paper,full_bracket,adaptive");
  double reprobe_drop = -1.0;  // >= 0: the adaptive scheduler's, else its default
  // Frames of the trajectory skipped before the first one the scheduler sees:
  // shifts every probe and set against the scene (each technique alike), to
  // tell a rule's gain from its timing's.
  int start_frames = 0;
};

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
  hs::mapping::MapComparison truth;
  // Matched pixels over all frames: valid, valid where the truth is known, of those wrong.
  uint64_t valid_pixels = 0, known_pixels = 0, bad_pixels = 0;
  int frames = 0;
  double validPerFrame() const { return frames ? static_cast<double>(valid_pixels) / frames : 0.0; }
  double badShare() const {
    return known_pixels ? static_cast<double>(bad_pixels) / static_cast<double>(known_pixels) : 0.0;
  }
  cv::Mat top_view;
};

// The run's camera as every technique's rig sees it (the scheduler left to the caller).
hs::experiments::RigOptions cameraOf(const Options& options, const std::string& scene) {
  hs::experiments::RigOptions rig_options;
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
  hs::experiments::ExperimentRig rig(cameraOf(options, scene));
  const std::vector<double> candidates = hs::experiments::evenSettings(kFixedCandidates);
  std::vector<double> totals(candidates.size(), 0.0);
  const double end_s = rig.camera().trajectoryDuration();
  for (int p = 0; p < kFixedPoints; ++p) {
    const double t = end_s * p / kFixedPoints;
    const double now = rig.camera().nextFrameTime();
    if (t > now) {
      rig.camera().skipFrames(static_cast<uint64_t>((t - now) / rig.camera().framePeriod()));
    }
    for (size_t i = 0; i < candidates.size(); ++i) {
      totals[i] +=
          hs::stereo::computeStatistics(rig.match(rig.grabSettled(candidates[i]))).valid_count;
    }
  }
  return candidates[std::max_element(totals.begin(), totals.end()) - totals.begin()];
}

RunResult runDrive(const Options& options, const std::string& scene,
                   hs::experiments::ExposureTechnique technique, double fixed_setting,
                   const hs::sim::VoxelSet& reference) {
  hs::experiments::RigOptions rig_options = cameraOf(options, scene);
  rig_options.scheduler = hs::experiments::schedulerFor(technique, fixed_setting);
  if (options.reprobe_drop >= 0.0) rig_options.scheduler.reprobe_drop = options.reprobe_drop;
  hs::experiments::ExperimentRig rig(rig_options);

  rig.camera().skipFrames(static_cast<uint64_t>(options.start_frames));
  hs::mapping::OccupancyParams occupancy;
  occupancy.resolution = options.resolution_m;
  hs::mapping::OccupancyMap map(occupancy, hs::mapping::IntegrationParams());
  const auto model = rig.camera().model();
  const double end_s = rig.camera().trajectoryDuration();
  std::vector<Eigen::Vector3d> path;
  RunResult result;
  for (uint64_t k = 0; rig.camera().nextFrameTime() <= end_s + 1e-9; ++k) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    if (const auto probe = rig.scheduler().takeProbeResult()) {
      std::cerr << "drive_experiment: " << scene << " " << hs::experiments::techniqueName(technique)
                << " probe at " << frame.stamp_s << " s: " << probe->status << "\n";
    }
    const auto quality = hs::stereo::evaluateDisparity(
        disparity.disparity, rig.camera().groundTruthDisparity(), kBadDisparityPx);
    result.valid_pixels += static_cast<uint64_t>(quality.valid);
    result.known_pixels += static_cast<uint64_t>(quality.valid_known);
    result.bad_pixels += static_cast<uint64_t>(quality.bad);
    ++result.frames;
    const Eigen::Isometry3d& pose = *frame.world_from_camera;
    path.push_back(pose.translation());
    if (k % options.frame_step != 0) continue;
    const cv::Mat points = hs::stereo::reprojectTo3d(disparity.disparity, model);
    hs::mapping::PointCloud cloud;
    cloud.reserve(points.total());
    for (auto it = points.begin<cv::Vec3f>(); it != points.end<cv::Vec3f>(); ++it) {
      cloud.emplace_back((*it)[0], (*it)[1], (*it)[2]);
    }
    map.integrate(hs::mapping::transformCloud(cloud, pose), pose.translation().cast<float>());
  }

  if (technique == hs::experiments::ExposureTechnique::kAdaptive) {
    std::cerr << "drive_experiment: " << scene << " adaptive: " << rig.scheduler().reprobesOnDrop()
              << " probes on a drop of N\n";
  }
  result.voxel_fill = map.statistics().occupied_voxels;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& key : reference.keys) centres.push_back(reference.centre(key));
  result.truth = hs::mapping::compareWithReference(map.tree(), centres, kToleranceVoxels);
  hs::mapping::TopViewOptions view;
  view.path = path;
  view.min_z = 0.25;
  view.max_z = 2.5;
  view.pixels_per_m = 20.0;
  std::ostringstream title;
  title << scene << " " << hs::experiments::techniqueName(technique) << ": " << result.voxel_fill
        << " voxels";
  view.title = title.str();
  result.top_view = hs::mapping::renderTopView(map.tree(), view);
  return result;
}

// The command line, every flag declared once with the option it sets.
hs::experiments::CommandLine commandLine(Options* o) {
  hs::experiments::CommandLine line("drive_experiment", usage());
  line.option("--out", &o->out)
      .option("--camera", &o->camera)
      .option("--scenes", &o->scenes, hs::experiments::splitList, hs::experiments::joinList)
      .option("--resolution", &o->resolution_m)
      .option("--width", &o->width)
      .option("--height", &o->height)
      .option("--frame-step", &o->frame_step)
      .option("--techniques", &o->techniques, hs::experiments::parseTechniques,
              hs::experiments::techniqueNames)
      .option("--reprobe-drop", &o->reprobe_drop)
      .option("--start-frames", &o->start_frames)
      .option("--without", &o->without, hs::experiments::splitList, hs::experiments::joinList)
      .option("--seed", &o->seed);
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Options options;
    const auto line = commandLine(&options);
    if (!line.parse(argc, argv)) return 0;
    options.frame_step = std::max(1, options.frame_step);
    if (options.start_frames < 0) throw std::invalid_argument("--start-frames must be >= 0");
    if (options.seed < 0) throw std::invalid_argument("--seed must be >= 0");
    {
      hs::camera::SimStereoCameraOptions check;  // unknown effect names fail here, not mid-run
      for (const auto& effect : options.without) hs::camera::withoutSimCameraEffect(effect, &check);
    }
    std::cout << "drive_experiment: " << line.settings() << std::endl;
    hs::experiments::createOutputDirectory(options.out);
    hs::experiments::Progress progress("drive_experiment",
                                       options.scenes.size() * options.techniques.size());
    std::ostringstream table;
    hs::experiments::JsonObject json;
    // The settings as the runs use them (runDrive's mapper, the truth's range).
    const hs::mapping::IntegrationParams integration;
    const hs::sim::VisibleSurfaceOptions truth_range;
    const hs::exposure::SchedulerConfig scheduler;
    table << std::fixed << std::setprecision(2)
          << "# Table II on the simulator: every exposure technique\n\n"
          << "Camera preset " << options.camera
          << (options.without.empty() ? ""
                                      : " without " + hs::experiments::joinList(options.without))
          << (options.seed == 1 ? "" : ", noise seed " + std::to_string(options.seed)) << ", "
          << options.width << "x" << options.height << ", voxels " << options.resolution_m
          << " m, hit threshold " << integration.hit_threshold << ", map range "
          << integration.max_range << " m, every " << options.frame_step
          << ". frame integrated; precision/recall against the surfaces a perfect sensor sees"
             " within "
          << truth_range.max_range_m << " m (tolerance " << kToleranceVoxels
          << " voxel). fixed: the best of " << kFixedCandidates << " settings at " << kFixedPoints
          << " points of the run; paper: the cycle with limit probing; full_bracket: "
          << scheduler.n_exposures
          << " settings over the full range; adaptive: coverage-chosen settings, probes without"
             " dead time. Matched pixels: valid disparities per frame, and the share of them more "
             "than "
          << kBadDisparityPx << " px from the true disparity.\n\n"
          << "| Run | Scene | Distance (m) | Technique | Voxel fill | Recall | Precision |"
             " Valid per frame | Wrong (%) | Paper voxel fill auto / multi |\n"
          << "|---|---|---|---|---|---|---|---|---|---|\n";
    int run = 0;
    for (const auto& scene : options.scenes) {
      ++run;
      hs::experiments::RigOptions probe;
      probe.scene = scene;
      probe.camera = "ideal";  // only its geometry is used, the same in every preset
      probe.width = options.width;
      probe.height = options.height;
      hs::experiments::ExperimentRig truth_rig(probe);
      hs::sim::VisibleSurfaceOptions truth_options;
      truth_options.resolution_m = options.resolution_m;
      const auto reference = hs::sim::computeVisibleSurfaceVoxels(
          &truth_rig.camera().renderer(), truth_rig.camera().model(), truth_options);
      const double distance = truth_rig.camera().scene().trajectory.length();
      std::string paper = "-";
      for (const auto& p : kPaper) {
        if (scene == p.scene)
          paper = std::to_string(p.auto_fill) + " / " + std::to_string(p.multi_fill);
      }

      std::vector<cv::Mat> views;
      hs::experiments::JsonObject scene_json;
      for (size_t k = 0; k < options.techniques.size(); ++k) {
        const auto technique = options.techniques[k];
        const double fixed = technique == hs::experiments::ExposureTechnique::kFixed
                                 ? bestFixedSetting(options, scene)
                                 : 50.0;
        const std::string& name = hs::experiments::techniqueName(technique);
        progress.step("run " + std::to_string(run) + " " + scene + ", " + name);
        const auto r = runDrive(options, scene, technique, fixed, reference);
        table << "| " << run << " | " << scene << " | " << std::setprecision(1) << distance << " | "
              << name
              << (technique == hs::experiments::ExposureTechnique::kFixed
                      ? " (" + std::to_string(static_cast<int>(std::lround(fixed))) + ")"
                      : std::string())
              << " | " << r.voxel_fill << " | " << std::setprecision(2) << r.truth.recall << " | "
              << r.truth.precision << " | " << std::setprecision(0) << r.validPerFrame() << " | "
              << std::setprecision(1) << 100.0 * r.badShare() << " | " << paper << " |\n";
        scene_json.add(name, hs::experiments::JsonObject()
                                 .add("voxel_fill", r.voxel_fill)
                                 .add("precision", r.truth.precision, 4)
                                 .add("recall", r.truth.recall, 4)
                                 .add("valid_per_frame", std::llround(r.validPerFrame()))
                                 .add("bad_share", r.badShare(), 4));
        views.push_back(r.top_view);
      }
      json.add(scene, scene_json);
      if (!views.empty()) {
        cv::imwrite(options.out + "/" + scene + "_top.png", hs::mapping::sideBySide(views));
      }
    }
    std::ofstream(options.out + "/table2.md") << table.str();
    std::cout << table.str() << "\nWritten to " << options.out << "/\n";
    // Last line: per scene, per technique, the map's numbers as one JSON object.
    std::cout << json.str() << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "drive_experiment: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
