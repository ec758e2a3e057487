// demo_report: puts runs of the pipeline side by side (scripts/run_demo's last
// step). Reads each run folder's run.yaml and map.bt (written by
// sim_run_monitor) and writes, in --out:
//   summary.md   one table, a column per run
//   map_top.png  the runs' maps from above, left to right, at one scale
// and prints the table and, as its last line, one JSON object {mode:
// {voxel_fill, precision, recall, frames_published, frames_matched,
// clouds_integrated, frames_dropped, mean_valid_fraction}} (precision and
// recall null for a run not compared with the truth).
//   demo_report --out results/demo results/demo/auto results/demo/bracket
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/eval/run_summary.h"
#include "hdr_stereo/mapping/map_file.h"
#include "hdr_stereo/mapping/occupied_voxels.h"
#include "hdr_stereo/mapping/top_view.h"

namespace hdr_stereo::eval {
namespace {

struct Run {
  std::string folder;
  RunSummary summary;
  std::unique_ptr<octomap::OcTree> map;
};

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

std::string table(const std::vector<Run>& runs) {
  using Cell = std::function<std::string(const RunSummary&)>;
  const std::vector<std::pair<std::string, Cell>> rows = {
      {"voxel fill (occupied voxels)", [](auto& s) { return std::to_string(s.occupied_voxels); }},
      {"precision vs ground truth",
       [](auto& s) { return s.compared_with_truth ? fixed(s.precision, 3) : std::string("-"); }},
      {"recall vs ground truth",
       [](auto& s) { return s.compared_with_truth ? fixed(s.recall, 3) : std::string("-"); }},
      {"voxels beyond the truth's range (not judged)",
       [](auto& s) {
         return s.compared_with_truth ? std::to_string(s.beyond_truth_voxels) : std::string("-");
       }},
      {"frames published", [](auto& s) { return std::to_string(s.frames.published); }},
      {"frames matched", [](auto& s) { return std::to_string(s.frames.matched); }},
      {"clouds integrated", [](auto& s) { return std::to_string(s.frames.integrated); }},
      {"frames dropped (by stereo + by mapper)",
       [](auto& s) {
         return std::to_string(s.frames.dropped()) + " (" +
                std::to_string(s.frames.droppedByStereo()) + " + " +
                std::to_string(s.frames.droppedByMapper()) + ")";
       }},
      {"mean valid fraction", [](auto& s) { return fixed(s.mean_valid_fraction, 3); }},
      {"limit probes", [](auto& s) { return std::to_string(s.limit_probes); }},
      {"mapper sensor model, max range (m)",
       [](auto& s) {
         return (s.sensor_model.empty() ? std::string("-") : s.sensor_model) + ", " +
                fixed(s.mapper_max_range_m, 1);
       }},
      {"scene time / wall time (s)",
       [](auto& s) { return fixed(s.scene_time_s, 1) + " / " + fixed(s.wall_time_s, 1); }},
  };
  std::ostringstream out;
  out << "| |";
  for (const auto& run : runs) out << " " << runLabel(run.summary) << " |";
  out << "\n|---|";
  for (size_t i = 0; i < runs.size(); ++i) out << "---|";
  out << "\n";
  for (const auto& [name, cell] : rows) {
    out << "| " << name << " |";
    for (const auto& run : runs) out << " " << cell(run.summary) << " |";
    out << "\n";
  }
  return out.str();
}

const char kUsage[] = "usage: demo_report --out DIR RUN_FOLDER [RUN_FOLDER ...]";

JsonObject jsonOf(const std::vector<Run>& runs) {
  JsonObject json;
  for (const auto& run : runs) {
    const auto& s = run.summary;
    const double nan = std::nan("");
    json.add(s.mode, JsonObject()
                         .add("voxel_fill", s.occupied_voxels)
                         .add("precision", s.compared_with_truth ? s.precision : nan, 4)
                         .add("recall", s.compared_with_truth ? s.recall : nan, 4)
                         .add("beyond_truth_voxels", s.beyond_truth_voxels)
                         .add("frames_published", s.frames.published)
                         .add("frames_matched", s.frames.matched)
                         .add("clouds_integrated", s.frames.integrated)
                         .add("frames_dropped", s.frames.dropped())
                         .add("mean_valid_fraction", s.mean_valid_fraction, 4));
  }
  return json;
}

}  // namespace
}  // namespace hdr_stereo::eval

int main(int argc, char** argv) {
  using namespace hdr_stereo::eval;
  std::string out;
  std::vector<std::string> folders;
  CommandLine line("demo_report", kUsage);
  line.option("--out", &out).positional(&folders);
  try {
    if (!line.parse(argc, argv)) return 0;
  } catch (const std::exception& error) {
    std::cerr << "demo_report: " << error.what() << "\n" << kUsage << "\n";
    return 2;
  }
  if (out.empty() || folders.empty()) {
    std::cerr << kUsage << "\n";
    return 2;
  }
  std::vector<Run> runs;
  for (const auto& folder : folders) runs.push_back({folder, {}, nullptr});
  try {
    for (auto& run : runs) {
      run.summary = readRunSummary(run.folder + "/run.yaml");
      if (!run.summary.map_path.empty())
        run.map = hdr_stereo::mapping::loadMap(run.summary.map_path);
    }
    // One extent for all maps, so that they compare at a glance.
    const octomap::OcTree empty(
        runs.front().summary.resolution_m > 0 ? runs.front().summary.resolution_m : 0.25);
    std::vector<hdr_stereo::mapping::TopViewOptions> views(runs.size());
    std::optional<hdr_stereo::mapping::TopViewExtent> extent;
    for (size_t i = 0; i < runs.size(); ++i) {
      auto& view = views[i];
      view.path = runs[i].summary.path;
      view.min_z = 0.25;  // between ground and roof: what a vehicle would hit
      view.max_z = 2.5;
      view.pixels_per_m = 30.0;
      const auto& s = runs[i].summary;
      view.title = s.scene + ", " + runLabel(s) + ": " + std::to_string(s.occupied_voxels) +
                   " voxels" +
                   (s.compared_with_truth
                        ? ", precision " + fixed(s.precision, 2) + ", recall " + fixed(s.recall, 2)
                        : std::string());
      // The ground truth sim_run_monitor saved beside the map: its outline, and
      // the map's voxels off it in their own colour.
      const std::string truth_path = runs[i].folder + "/truth.bt";
      if (std::ifstream(truth_path).good()) {
        const auto truth = hdr_stereo::mapping::loadMap(truth_path);
        const double r = truth->getResolution();
        // A pruned leaf stands for all the voxels it covers.
        for (const auto& cell : hdr_stereo::mapping::occupiedCells(*truth)) {
          const int n = std::max(1, static_cast<int>(std::lround(cell.size / r)));
          const Eigen::Vector3d first = cell.centre - Eigen::Vector3d::Constant((n - 1) * r / 2);
          for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
              for (int k = 0; k < n; ++k)
                view.truth.push_back(first + r * Eigen::Vector3d(i, j, k));
        }
      }
      const auto e = hdr_stereo::mapping::topViewExtent(runs[i].map ? *runs[i].map : empty, view);
      extent = extent ? hdr_stereo::mapping::unite(*extent, e) : e;
    }
    std::vector<cv::Mat> images;
    for (size_t i = 0; i < runs.size(); ++i) {
      views[i].extent = extent;
      images.push_back(
          hdr_stereo::mapping::renderTopView(runs[i].map ? *runs[i].map : empty, views[i]));
    }
    const std::string png = out + "/map_top.png";
    if (!cv::imwrite(png, hdr_stereo::mapping::sideBySide(images))) {
      throw std::runtime_error("cannot write " + png);
    }

    std::ostringstream md;
    const auto& first = runs.front().summary;
    md << "# hdr_stereo demo: " << first.scene << ", ";
    for (size_t i = 0; i < runs.size(); ++i) md << (i ? " vs " : "") << runLabel(runs[i].summary);
    md << "\n\nThe live ROS pipeline (camera_node on the simulator, stereo_node, mapper_node) on "
          "simulated time; map at "
       << first.resolution_m
       << " m compared with the voxels a perfect sensor sees along the drive (tolerance one "
          "voxel). A dropped frame is one the camera published that was never matched, or "
          "matched but never integrated into the map.\n\n"
       << table(runs) << "\nMaps from above (left to right as in the table): " << png << "\n";
    for (const auto& run : runs) {
      if (!run.summary.error.empty()) {
        md << "\nRun " << run.summary.mode << " incomplete: " << run.summary.error << "\n";
      }
    }
    std::ofstream(out + "/summary.md") << md.str();
    std::cout << md.str();
    // Last line: the runs' numbers as one JSON object, for scripts.
    std::cout << jsonOf(runs).str() << std::endl;
    for (const auto& run : runs) {
      if (!run.summary.error.empty()) return 1;
    }
  } catch (const std::exception& error) {
    std::cerr << "demo_report: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
