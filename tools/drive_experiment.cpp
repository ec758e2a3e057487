// drive_experiment: the paper's moving-camera test (Sec. V-D, Table II, Fig. 7)
// on the six simulated vehicle runs, with the package's own scheduler, matcher
// and mapper (no ROS). For each run and each exposure technique (auto exposure,
// multi-exposure = bracketing with limit probing), every frame is matched,
// reprojected, moved into the world by the ground-truth pose and integrated
// into a log-odds OctoMap. Reports voxel fill (the paper's metric) and, since
// the simulator knows the truth, precision and recall of the occupied voxels
// against the surfaces a perfect sensor would have seen.
// usage: drive_experiment [--out DIR] [--camera realistic|ideal] [--scenes a,b,...]
//                         [--resolution M]
//                         [--width W --height H] [--frame-step K]
// Writes DIR/table2.md and DIR/<scene>_top.png (auto left, multi-exposure right).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "experiment_rig.h"
#include "hdr_stereo/mapping/ground_truth_comparison.h"
#include "hdr_stereo/mapping/occupancy_map.h"
#include "hdr_stereo/mapping/point_cloud.h"
#include "hdr_stereo/mapping/top_view.h"
#include "hdr_stereo/sim/visible_surfaces.h"
#include "hdr_stereo/stereo/disparity_statistics.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace hs = hdr_stereo;

namespace {

struct Options {
  std::string out = "results/drives";
  std::vector<std::string> scenes = {"shed_drive",        "shadow_obstacle",
                                     "loading_dock",      "indoor_outdoor_indoor",
                                     "industrial_street", "underpass"};
  double resolution_m = 0.25;        // the paper's vehicle experiments
  std::string camera = "realistic";  // simulated camera preset: realistic or ideal
  int width = 640;
  int height = 480;
  int frame_step = 1;  // integrate every k-th frame (the exposure loop still sees every frame)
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
  double mean_valid_fraction = 0.0;
  cv::Mat top_view;
};

RunResult runDrive(const Options& options, const std::string& scene,
                   hs::exposure::ExposureMode mode, const hs::sim::VoxelSet& reference) {
  hs::experiments::RigOptions rig_options;
  rig_options.scene = scene;
  rig_options.camera = options.camera;
  rig_options.width = options.width;
  rig_options.height = options.height;
  rig_options.scheduler.mode = mode;
  hs::experiments::ExperimentRig rig(rig_options);

  hs::mapping::OccupancyParams occupancy;
  occupancy.resolution = options.resolution_m;
  hs::mapping::OccupancyMap map(occupancy, hs::mapping::IntegrationParams());
  const auto model = rig.camera().model();
  const double end_s = rig.camera().trajectoryDuration();
  std::vector<Eigen::Vector3d> path;
  double valid_sum = 0.0;
  int frames = 0;
  for (uint64_t k = 0; rig.camera().nextFrameTime() <= end_s + 1e-9; ++k) {
    const auto frame = rig.step();
    const auto disparity = rig.matchAndReport(frame);
    valid_sum += hs::stereo::computeStatistics(disparity).valid_fraction;
    ++frames;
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

  RunResult result;
  result.voxel_fill = map.statistics().occupied_voxels;
  std::vector<Eigen::Vector3d> centres;
  for (const auto& key : reference.keys) centres.push_back(reference.centre(key));
  result.truth = hs::mapping::compareWithReference(map.tree(), centres, 1);
  result.mean_valid_fraction = frames ? valid_sum / frames : 0.0;
  hs::mapping::TopViewOptions view;
  view.path = path;
  view.min_z = 0.25;
  view.max_z = 2.5;
  view.pixels_per_m = 20.0;
  std::ostringstream title;
  title << scene << " " << hs::exposure::exposureModeName(mode) << ": " << result.voxel_fill
        << " voxels";
  view.title = title.str();
  result.top_view = hs::mapping::renderTopView(map.tree(), view);
  return result;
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
    else if (arg == "--scenes")
      options.scenes = split(value());
    else if (arg == "--resolution")
      options.resolution_m = std::stod(value());
    else if (arg == "--camera")
      options.camera = value();
    else if (arg == "--width")
      options.width = std::stoi(value());
    else if (arg == "--height")
      options.height = std::stoi(value());
    else if (arg == "--frame-step")
      options.frame_step = std::max(1, std::stoi(value()));
    else
      throw std::invalid_argument("unknown argument " + arg +
                                  " (known: --out --camera --scenes --resolution --width --height"
                                  " --frame-step)");
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options options = parse(argc, argv);
    hs::experiments::createOutputDirectory(options.out);
    std::ostringstream table;
    table << std::fixed << std::setprecision(2)
          << "# Table II on the simulator: auto exposure vs multi-exposure\n\n"
          << options.width << "x" << options.height << ", voxels " << options.resolution_m
          << " m, hit threshold 2, every " << options.frame_step
          << ". frame integrated; precision/recall against the surfaces a perfect sensor sees"
             " within 15 m (tolerance 1 voxel).\n\n"
          << "| Run | Scene | Distance (m) | Voxel fill auto | Voxel fill multi | Recall auto |"
             " Recall multi | Precision auto | Precision multi | Paper auto / multi |\n"
          << "|---|---|---|---|---|---|---|---|---|---|\n";
    int run = 0;
    for (const auto& scene : options.scenes) {
      ++run;
      const auto started = std::chrono::steady_clock::now();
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

      const auto automatic = runDrive(options, scene, hs::exposure::ExposureMode::kAuto, reference);
      const auto multi = runDrive(options, scene, hs::exposure::ExposureMode::kBracket, reference);
      cv::Mat both;
      cv::Mat left = automatic.top_view, right = multi.top_view;
      if (left.rows != right.rows) {
        const int rows = std::max(left.rows, right.rows);
        cv::copyMakeBorder(left, left, 0, rows - left.rows, 0, 0, cv::BORDER_CONSTANT,
                           cv::Scalar(255, 255, 255));
        cv::copyMakeBorder(right, right, 0, rows - right.rows, 0, 0, cv::BORDER_CONSTANT,
                           cv::Scalar(255, 255, 255));
      }
      cv::hconcat(
          std::vector<cv::Mat>{left, cv::Mat(left.rows, 4, CV_8UC3, cv::Scalar(0, 0, 0)), right},
          both);
      cv::imwrite(options.out + "/" + scene + "_top.png", both);

      std::string paper = "-";
      for (const auto& p : kPaper) {
        if (scene == p.scene)
          paper = std::to_string(p.auto_fill) + " / " + std::to_string(p.multi_fill);
      }
      table << "| " << run << " | " << scene << " | " << std::setprecision(1) << distance << " | "
            << automatic.voxel_fill << " | " << multi.voxel_fill << " | " << std::setprecision(2)
            << automatic.truth.recall << " | " << multi.truth.recall << " | "
            << automatic.truth.precision << " | " << multi.truth.precision << " | " << paper
            << " |\n";
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::cerr << "drive_experiment: " << scene << " done in " << std::fixed
                << std::setprecision(0) << seconds << " s\n";
    }
    std::ofstream(options.out + "/table2.md") << table.str();
    std::cout << table.str() << "\nWritten to " << options.out << "/\n";
  } catch (const std::exception& error) {
    std::cerr << "drive_experiment: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
