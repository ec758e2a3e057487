#include "hdr_stereo/camera/sim_camera_preset.h"

#include <stdexcept>

namespace hdr_stereo::camera {

SimCameraPreset parseSimCameraPreset(const std::string& name) {
  return common::parseEnum(kSimCameraPresetNames, "camera preset", name);
}

std::string toString(SimCameraPreset preset) {
  return common::enumName(kSimCameraPresetNames, preset, "realistic");
}

namespace {

// One effect of the realistic preset: what taking it back resets to the ideal's.
struct Effect {
  const char* name;
  void (*take_back)(const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options);
};

const Effect kEffects[] = {
    {"glare", [](const SimStereoCameraOptions& ideal,
                 SimStereoCameraOptions* options) { options->glare = ideal.glare; }},
    {"motion_blur",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->motion_blur_step_px = ideal.motion_blur_step_px;
       options->motion_blur_max_sub_poses = ideal.motion_blur_max_sub_poses;
     }},
    {"companding",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->sensor.response = ideal.sensor.response;
     }},
    {"fixed_pattern",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->sensor.prnu = ideal.sensor.prnu;
       options->sensor.dsnu_e = ideal.sensor.dsnu_e;
       options->sensor.dark_current_e_per_s = ideal.sensor.dark_current_e_per_s;
       options->right_gain_ratio = ideal.right_gain_ratio;
     }},
    {"indirect_light",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->rendering.indirect_light = ideal.rendering.indirect_light;
       options->rendering.indirect = ideal.rendering.indirect;
     }},
    {"weak_textures",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->rendering.weak_textures = ideal.rendering.weak_textures;
     }},
    {"feature_delays",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->gain_lag_frames = ideal.gain_lag_frames;
     }},
    {"command_jitter",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->command_jitter_probability = ideal.command_jitter_probability;
     }},
    {"flicker",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->rendering.flicker = ideal.rendering.flicker;
     }},
    {"gloss",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->rendering.gloss = ideal.rendering.gloss;
     }},
    {"eye_phase",
     [](const SimStereoCameraOptions& ideal, SimStereoCameraOptions* options) {
       options->eye_lag_probability = ideal.eye_lag_probability;
     }},
};

}  // namespace

void applySimCameraPreset(SimCameraPreset preset, SimStereoCameraOptions* options) {
  const SimStereoCameraOptions ideal;
  for (const Effect& effect : kEffects) effect.take_back(ideal, options);
  if (preset == SimCameraPreset::kIdeal) return;

  sim::SensorParameters& sensor = options->sensor;
  // The reference sensor (MT9V022) in its companding mode, which 8-bit
  // machine-vision set-ups use to hold more of the scene.
  sensor.response = sim::SensorResponse::kCompanded;
  // Typical of CMOS sensors of its class: ~1 % PRNU, a few electrons of DSNU,
  // and a dark current of a warm camera (doubling every ~7 K; ~12 e- at 40 ms).
  sensor.prnu = 0.01;
  sensor.dsnu_e = 5.0;
  sensor.dark_current_e_per_s = 300.0;
  // Veiling glare: 4 % of each point's light over tens of pixels (glare
  // indices of a few percent are usual for machine-vision lenses).
  options->glare.components = {{0.02, 8.0}, {0.02, 40.0}};
  // Sub-poses at most 2 px of image motion apart (a 40 ms shutter at 1.5 m/s
  // blurs a surface 3 m ahead ~6 px at the image edge): 2 px steps keep a
  // 40 ms frame of a drive within the 25 ms budget (bench_sim); a 15x15
  // matching window does not tell them from a continuous blur.
  options->motion_blur_step_px = 2.0;
  // Beyond 16 px of motion (a wall 3 m to the side at 1.5 m/s and 40 ms is
  // 27 px) the steps grow: 8 renders per eye at most.
  options->motion_blur_max_sub_poses = 8;
  // Two cameras of one model differ by a few percent in gain.
  options->right_gain_ratio = 1.02;
  options->rendering.indirect_light = true;
  options->rendering.weak_textures = true;
  // Exposure transitions (doc/simulator.md, "Exposure transitions"). Gain
  // takes effect a frame before the shutter: libcamera's default sensor
  // delays (exposure 2 frames, analogue gain 1), for sensors it has no
  // measurement of.
  options->gain_lag_frames = -1;
  // Assumed, not measured: one command in five lands after the sensor latched
  // the next frame's settings (a host whose write comes 8 ms later than usual
  // at 25 Hz once in five frames).
  options->command_jitter_probability = 0.2;
  // Free-running eyes are 0 to half a period apart (the capture keeps them
  // within that, doc/dc1394.md); a command falls between their latches with
  // the chance of their offset in periods, 0.25 on average.
  options->eye_lag_probability = 0.25;
  // The lamps' mains flicker and the materials' gloss, by what the scene
  // file gives each lamp and material (doc/simulator.md).
  options->rendering.flicker = true;
  options->rendering.gloss = true;
}

const std::vector<std::string>& simCameraEffects() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const Effect& effect : kEffects) all.push_back(effect.name);
    return all;
  }();
  return names;
}

void withoutSimCameraEffect(const std::string& effect, SimStereoCameraOptions* options) {
  for (const Effect& known : kEffects) {
    if (effect == known.name) {
      known.take_back(SimStereoCameraOptions(), options);
      return;
    }
  }
  std::string names;
  for (const auto& name : simCameraEffects()) names += (names.empty() ? "" : ", ") + name;
  throw std::invalid_argument("camera effect '" + effect + "' is not one of " + names);
}

}  // namespace hdr_stereo::camera
