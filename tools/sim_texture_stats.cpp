// sim_texture_stats: per shipped scene, the share of the left eye's view
// along the trajectory that is weakly textured (texture contrast <= 0.1 as
// the camera preset renders it: painted walls, roofs, worn asphalt; emitters
// and untextured faces included), and the share that is sky (or background).
// Samples 40 poses evenly over the trajectory (one for a static scene).
//   sim_texture_stats [--camera realistic|ideal] [scene ...]
// Prints its settings, a markdown table and, as its last line, one JSON object
// {scene: {weak, sky, rich}} (fractions of the view).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/eval/experiment_cli.h"
#include "hdr_stereo/sim/rasterizer.h"
#include "hdr_stereo/sim/scene_file.h"

int main(int argc, char** argv) {
  constexpr double kWeakContrast = 0.1;
  constexpr int kSamples = 40;
  hdr_stereo::camera::SimCameraPreset preset = hdr_stereo::camera::SimCameraPreset::kRealistic;
  std::vector<std::string> scenes;
  hdr_stereo::eval::CommandLine line(
      "sim_texture_stats", "usage: sim_texture_stats [--camera realistic|ideal] [scene ...]");
  line.option(
          "--camera",
          [&](const std::string& v) { preset = hdr_stereo::camera::parseSimCameraPreset(v); },
          [&] { return hdr_stereo::camera::toString(preset); })
      .positional(&scenes);
  try {
    if (!line.parse(argc, argv)) return 0;
  } catch (const std::exception& e) {
    std::cerr << "sim_texture_stats: " << e.what() << "\n";
    return 2;
  }
  if (scenes.empty()) {
    scenes = {"corner_lamp",           "shed_drive",        "shadow_obstacle", "loading_dock",
              "indoor_outdoor_indoor", "industrial_street", "underpass"};
  }
  hdr_stereo::camera::SimStereoCameraOptions options;
  hdr_stereo::camera::applySimCameraPreset(preset, &options);
  const auto model = hdr_stereo::StereoCameraModel::reference(options.width, options.height);
  std::cout << "sim_texture_stats: " << line.settings() << ", " << model.width << "x"
            << model.height << ", weak: texture contrast <= " << kWeakContrast << ", " << kSamples
            << " poses along a trajectory\n";
  hdr_stereo::eval::JsonObject json;
  std::cout << "| scene (" << hdr_stereo::camera::toString(preset)
            << ") | weakly textured | sky or background | richly textured |\n|---|---|---|---|\n";
  for (const auto& name : scenes) {
    try {
      const hdr_stereo::sim::Scene scene =
          hdr_stereo::sim::loadSceneFile(hdr_stereo::sim::resolveScenePath(name));
      std::vector<bool> weak(scene.quads.size());
      for (size_t q = 0; q < scene.quads.size(); ++q) {
        const auto& texture = scene.quads[q].texture;
        double contrast = texture.contrast;
        if (options.rendering.weak_textures && texture.realistic_contrast >= 0.0) {
          contrast = texture.realistic_contrast;
        }
        weak[q] = texture.kind == hdr_stereo::sim::TextureSpec::Kind::kProcedural &&
                  contrast <= kWeakContrast;
      }
      const double duration = scene.trajectory.duration();
      const int samples = duration > 0.0 ? kSamples : 1;
      double weak_pixels = 0, sky_pixels = 0, total = 0;
      hdr_stereo::sim::Raster raster;
      for (int s = 0; s < samples; ++s) {
        hdr_stereo::sim::View view;
        view.width = model.width;
        view.height = model.height;
        view.fx = model.fx;
        view.fy = model.fy;
        view.cx = model.cx;
        view.cy = model.cy;
        view.far_m = scene.max_range_m;
        view.world_from_view =
            scene.trajectory.worldFromCamera(samples > 1 ? duration * s / (samples - 1) : 0.0);
        hdr_stereo::sim::rasterize(scene.quads, view, &raster);
        for (int i = 0; i < static_cast<int>(raster.quad.total()); ++i) {
          const int id = raster.quad(i);
          if (id < 0) {
            ++sky_pixels;
          } else if (weak[id]) {
            ++weak_pixels;
          }
          ++total;
        }
      }
      std::printf("| %s | %.0f %% | %.0f %% | %.0f %% |\n", name.c_str(), 100 * weak_pixels / total,
                  100 * sky_pixels / total, 100 * (total - weak_pixels - sky_pixels) / total);
      std::fflush(stdout);
      json.add(name, hdr_stereo::eval::JsonObject()
                         .add("weak", weak_pixels / total, 4)
                         .add("sky", sky_pixels / total, 4)
                         .add("rich", (total - weak_pixels - sky_pixels) / total, 4));
    } catch (const std::exception& e) {
      std::cerr << name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cout << json.str() << std::endl;
  return 0;
}
