// Time to render one 640x480 stereo pair with ground truth (left depth and
// disparity) through the sensor model, per shipped scene, on one core.
// Target: <= 15 ms, so the simulated camera keeps 25 Hz beside stereo and mapping.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace {

void BM_RenderStereoPair(benchmark::State& state, const std::string& scene) {
  const std::string path = hdr_stereo::sim::shippedScenesDirectory() + "/" + scene + ".yaml";
  hdr_stereo::camera::SimStereoCameraOptions options;
  auto camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
  hdr_stereo::camera::StereoFrame frame;
  std::string error;
  // Frames spread over the whole trajectory (40 per lap), so that every part is timed.
  const uint64_t lap = static_cast<uint64_t>(camera->trajectoryDuration() / camera->framePeriod());
  const uint64_t stride = std::max<uint64_t>(1, lap / 40);
  for (auto _ : state) {
    if (lap > 0 && camera->nextSequence() > lap) {
      state.PauseTiming();
      camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
      state.ResumeTiming();
    }
    if (!camera->grab(&frame, &error)) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(frame.left.data);
    camera->skipFrames(stride - 1);
  }
}

// Scene load: textures, light maps (shadow maps, lamp shadow rays) and mips.
void BM_LoadScene(benchmark::State& state, const std::string& scene) {
  const std::string path = hdr_stereo::sim::shippedScenesDirectory() + "/" + scene + ".yaml";
  for (auto _ : state) {
    hdr_stereo::sim::SceneRenderer renderer(hdr_stereo::sim::loadSceneFile(path));
    benchmark::DoNotOptimize(&renderer);
  }
}

}  // namespace

#define HDR_STEREO_SCENE_BENCHMARK(scene) \
  BENCHMARK_CAPTURE(BM_RenderStereoPair, scene, std::string(#scene))->Unit(benchmark::kMillisecond)

HDR_STEREO_SCENE_BENCHMARK(corner_lamp);
HDR_STEREO_SCENE_BENCHMARK(shed_drive);
HDR_STEREO_SCENE_BENCHMARK(shadow_obstacle);
HDR_STEREO_SCENE_BENCHMARK(loading_dock);
HDR_STEREO_SCENE_BENCHMARK(indoor_outdoor_indoor);
HDR_STEREO_SCENE_BENCHMARK(industrial_street);
HDR_STEREO_SCENE_BENCHMARK(underpass);
BENCHMARK_CAPTURE(BM_LoadScene, corner_lamp, std::string("corner_lamp"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadScene, industrial_street, std::string("industrial_street"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
