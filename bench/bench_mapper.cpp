// Speed of integrating one realistic 640x480 stereo cloud (Middlebury ground
// truth scaled to depths up to 15 m; and at 1280x960, a Bumblebee XB3's size,
// four times the points) into an empty OcTree: our integrator
// (binning, deduplicated exact rays, one sorted tree pass) against OctoMap's
// insertPointCloud, raw (octomap_server's path) and discretized. Names differ
// only in hdr_stereo / octomap_raw / octomap_discrete, so ratios read off
// directly. Time is per iteration = all 12 clouds; items_per_second = clouds/s.
// Run: build/devel/lib/hdr_stereo/bench_mapper --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true (one line)
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "../test/middlebury_cloud.h"
#include "hdr_stereo/mapping/cloud_integrator.h"
#include "hdr_stereo/mapping/mapper_ranges.h"

namespace {

using hdr_stereo::mapping::CloudIntegrator;
using hdr_stereo::mapping::IntegrationParams;
using hdr_stereo::mapping::PointCloud;

constexpr double kMaxRange = hdr_stereo::mapping::kConstantModelMaxRange;

struct Cloud {
  PointCloud points;                   // organised, with NaN for unknown disparity
  octomap::Pointcloud octomap_points;  // finite points only, as octomap_server passes them
  Eigen::Vector3f origin;
};

// The 12 clouds at one size, made once per size.
std::vector<Cloud> makeClouds(int width, int height) {
  std::vector<Cloud> out;
  int index = 0;
  for (const std::string& scene : hdr_stereo::test::middleburyScenes()) {
    for (int view : {1, 5}) {
      const auto pose = hdr_stereo::test::worldFromCamera(0.1 * index++);
      Cloud cloud;
      cloud.points = hdr_stereo::mapping::transformCloud(
          hdr_stereo::test::middleburyCloud(HDR_STEREO_DATA_DIR, scene, view, kMaxRange, width,
                                            height),
          pose);
      for (const auto& p : cloud.points) {
        if (p.allFinite()) cloud.octomap_points.push_back(p.x(), p.y(), p.z());
      }
      cloud.origin = pose.translation().cast<float>();
      out.push_back(std::move(cloud));
    }
  }
  return out;
}

const std::vector<Cloud>& clouds(int width) {
  // Each made on first use: a run of one size does not wait for the other.
  if (width == 1280) {
    static const std::vector<Cloud> xb3 = makeClouds(1280, 960);
    return xb3;
  }
  static const std::vector<Cloud> reference = makeClouds(640, 480);
  return reference;
}

enum class Method { kHdrStereo, kOctomapRaw, kOctomapDiscrete };

void integrateCloud(benchmark::State& state, Method method, double resolution, int threads,
                    int hit_threshold, int width /* 640 or 1280 */) {
  const auto& all = clouds(width);
  IntegrationParams params;
  params.min_range = 0.0;
  params.max_range = kMaxRange;
  params.hit_threshold = hit_threshold;
  params.threads = threads;
  CloudIntegrator integrator(params);
  // Every iteration integrates all clouds, each into an empty tree, so that
  // all methods do the same work; items are clouds.
  std::size_t leaves = 0;
  std::size_t voxels_changed = 0;
  for (auto _ : state) {
    for (const Cloud& cloud : all) {
      state.PauseTiming();
      auto tree = std::make_unique<octomap::OcTree>(resolution);
      state.ResumeTiming();
      switch (method) {
        case Method::kHdrStereo:
          integrator.integrate(cloud.points, cloud.origin, *tree);
          break;
        case Method::kOctomapRaw:
        case Method::kOctomapDiscrete:
          tree->insertPointCloud(
              cloud.octomap_points,
              octomap::point3d(cloud.origin.x(), cloud.origin.y(), cloud.origin.z()), kMaxRange,
              false, method == Method::kOctomapDiscrete);
          break;
      }
      state.PauseTiming();
      leaves += tree->getNumLeafNodes();
      voxels_changed += tree->size();
      tree.reset();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * all.size()));
  state.counters["leaves_per_cloud"] = benchmark::Counter(
      static_cast<double>(leaves) / static_cast<double>(state.iterations() * all.size()));
  state.counters["nodes_per_cloud"] = benchmark::Counter(
      static_cast<double>(voxels_changed) / static_cast<double>(state.iterations() * all.size()));
}

// With --benchmark_repetitions, the fastest repetition: on a shared machine the
// least disturbed one.
double minimum(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}

void registerAll() {
  const std::pair<Method, const char*> methods[] = {{Method::kHdrStereo, "hdr_stereo"},
                                                    {Method::kOctomapRaw, "octomap_raw"},
                                                    {Method::kOctomapDiscrete, "octomap_discrete"}};
  for (double resolution : {0.25, 0.1}) {
    const std::string res = resolution == 0.25 ? "res_0.25m" : "res_0.10m";
    for (const auto& [method, name] : methods) {
      // Threshold 1: the same map as octomap_discrete, so equal work.
      benchmark::RegisterBenchmark(
          ("integrate_cloud/" + std::string(name) + "/" + res + "/threads_1").c_str(),
          integrateCloud, method, resolution, 1, 1, 640)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->ComputeStatistics("min", minimum);
    }
    benchmark::RegisterBenchmark(("integrate_cloud/hdr_stereo/" + res + "/threads_2").c_str(),
                                 integrateCloud, Method::kHdrStereo, resolution, 2, 1, 640)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->ComputeStatistics("min", minimum);
    benchmark::RegisterBenchmark(
        ("integrate_cloud/hdr_stereo/" + res + "/threads_1/hit_threshold_2").c_str(),
        integrateCloud, Method::kHdrStereo, resolution, 1, 2, 640)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->ComputeStatistics("min", minimum);
  }
  // A Bumblebee XB3's 1280x960 clouds at the vehicle voxel, one and two threads.
  for (const auto& [method, name] : methods) {
    benchmark::RegisterBenchmark(
        ("integrate_cloud/" + std::string(name) + "/1280x960/res_0.25m/threads_1").c_str(),
        integrateCloud, method, 0.25, 1, 1, 1280)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->ComputeStatistics("min", minimum);
  }
  benchmark::RegisterBenchmark("integrate_cloud/hdr_stereo/1280x960/res_0.25m/threads_2",
                               integrateCloud, Method::kHdrStereo, 0.25, 2, 1, 1280)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->ComputeStatistics("min", minimum);
}

}  // namespace

int main(int argc, char** argv) {
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
