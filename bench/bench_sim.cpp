// Time to render one 640x480 stereo pair with ground truth (left depth and
// disparity) through the sensor model, per shipped scene, on one core, for
// both camera presets side by side. Targets: ideal <= 15 ms (as before the
// presets), realistic <= 25 ms, so the simulated camera keeps 25 Hz beside
// stereo and mapping. The realistic preset's cost grows with the shutter
// (motion blur: one render per pixel of image motion), so it is timed at the
// camera's initial 5 ms and at the longest shutter, one frame period (40 ms).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>
#include <string>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace {

// shutter_s 0: a bracket, a new shutter every frame (0.2, 0.8, 3, 11, 40 ms),
// so that the lamps' flicker is averaged anew every frame.
void BM_RenderStereoPair(benchmark::State& state, const std::string& scene,
                         hdr_stereo::camera::SimCameraPreset preset, double shutter_s) {
  const double bracket[5] = {0.0002, 0.0008, 0.003, 0.011, 0.04};
  const std::string path = hdr_stereo::sim::shippedScenesDirectory() + "/" + scene + ".yaml";
  hdr_stereo::camera::SimStereoCameraOptions options;
  hdr_stereo::camera::applySimCameraPreset(preset, &options);
  options.initial_exposure.shutter_s = shutter_s > 0.0 ? shutter_s : bracket[0];
  if (shutter_s <= 0.0) options.response_delay_s = 0.0;
  auto camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
  hdr_stereo::camera::StereoFrame frame;
  std::string error;
  // Frames spread over the whole trajectory (40 per lap), so that every part is timed.
  const uint64_t lap = static_cast<uint64_t>(camera->trajectoryDuration() / camera->framePeriod());
  const uint64_t stride = std::max<uint64_t>(1, lap / 40);
  uint64_t sub_poses = 0, frames = 0;
  for (auto _ : state) {
    if (lap > 0 && camera->nextSequence() > lap) {
      state.PauseTiming();
      camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
      state.ResumeTiming();
    }
    if (shutter_s <= 0.0) camera->commandExposure({bracket[frames % 5], 0.0});
    if (!camera->grab(&frame, &error)) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(frame.left.data);
    sub_poses += camera->lastSubPoses();
    ++frames;
    camera->skipFrames(stride - 1);
  }
  state.counters["sub_poses"] = frames ? static_cast<double>(sub_poses) / frames : 0.0;
}

// Scene load: textures, light maps (shadow maps, lamp shadow rays) and mips;
// realistic: and the bounce of indirect light.
void BM_LoadScene(benchmark::State& state, const std::string& scene,
                  hdr_stereo::camera::SimCameraPreset preset) {
  const std::string path = hdr_stereo::sim::shippedScenesDirectory() + "/" + scene + ".yaml";
  hdr_stereo::camera::SimStereoCameraOptions options;
  hdr_stereo::camera::applySimCameraPreset(preset, &options);
  for (auto _ : state) {
    hdr_stereo::sim::SceneRenderer renderer(hdr_stereo::sim::loadSceneFile(path),
                                            options.rendering);
    benchmark::DoNotOptimize(&renderer);
  }
}

}  // namespace

constexpr auto kIdeal = hdr_stereo::camera::SimCameraPreset::kIdeal;
constexpr auto kRealistic = hdr_stereo::camera::SimCameraPreset::kRealistic;

// Per scene: ideal (at the initial 5 ms, as before the presets), realistic at
// 5 ms, at 40 ms and bracketed.
#define HDR_STEREO_SCENE_BENCHMARK(scene)                                                         \
  BENCHMARK_CAPTURE(BM_RenderStereoPair, scene##_ideal, std::string(#scene), kIdeal, 0.005)       \
      ->Unit(benchmark::kMillisecond);                                                            \
  BENCHMARK_CAPTURE(BM_RenderStereoPair, scene##_realistic, std::string(#scene), kRealistic,      \
                    0.005)                                                                        \
      ->Unit(benchmark::kMillisecond);                                                            \
  BENCHMARK_CAPTURE(BM_RenderStereoPair, scene##_realistic_40ms, std::string(#scene), kRealistic, \
                    0.04)                                                                         \
      ->Unit(benchmark::kMillisecond);                                                            \
  BENCHMARK_CAPTURE(BM_RenderStereoPair, scene##_realistic_bracket, std::string(#scene),          \
                    kRealistic, 0.0)                                                              \
      ->Unit(benchmark::kMillisecond)

HDR_STEREO_SCENE_BENCHMARK(corner_lamp);
HDR_STEREO_SCENE_BENCHMARK(shed_drive);
HDR_STEREO_SCENE_BENCHMARK(shadow_obstacle);
HDR_STEREO_SCENE_BENCHMARK(loading_dock);
HDR_STEREO_SCENE_BENCHMARK(indoor_outdoor_indoor);
HDR_STEREO_SCENE_BENCHMARK(industrial_street);
HDR_STEREO_SCENE_BENCHMARK(underpass);
BENCHMARK_CAPTURE(BM_LoadScene, corner_lamp_ideal, std::string("corner_lamp"), kIdeal)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadScene, corner_lamp_realistic, std::string("corner_lamp"), kRealistic)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadScene, industrial_street_ideal, std::string("industrial_street"), kIdeal)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LoadScene, industrial_street_realistic, std::string("industrial_street"),
                  kRealistic)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
