// Time to render one 640x480 stereo pair with ground truth (left depth and
// disparity) through the sensor model, per shipped scene, on one core.
// Target: <= 15 ms, so the simulated camera keeps 25 Hz beside stereo and mapping.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"

namespace {

void BM_RenderStereoPair(benchmark::State& state, const std::string& scene) {
  const std::string path = hdr_stereo::sim::shippedScenesDirectory() + "/" + scene + ".yaml";
  hdr_stereo::camera::SimStereoCameraOptions options;
  auto camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
  hdr_stereo::camera::StereoFrame frame;
  std::string error;
  // Drive along the whole trajectory, restarting at its end, so that every part is timed.
  const double duration = camera->trajectoryDuration();
  for (auto _ : state) {
    if (duration > 0.0 && camera->nextFrameTime() > duration) {
      state.PauseTiming();
      camera = std::make_unique<hdr_stereo::camera::SimStereoCamera>(path, options);
      state.ResumeTiming();
    }
    if (!camera->grab(&frame, &error)) state.SkipWithError(error.c_str());
    benchmark::DoNotOptimize(frame.left.data);
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_RenderStereoPair, corner_lamp, std::string("corner_lamp"))
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
