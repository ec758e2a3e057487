#pragma once

// The simulated camera as a whole: `ideal` is the simulator before the realism
// effects (linear 8-bit output, no fixed-pattern noise, no glare, no motion blur,
// identical eyes, hand-set bounce light, every surface richly textured),
// `realistic` pays the costs a real camera and site impose on bracketing
// (doc/simulator.md, "Camera presets"). Experiments and the main job default
// to `realistic`.

#include <array>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/common/enum_names.h"

namespace hdr_stereo::camera {

enum class SimCameraPreset { kIdeal, kRealistic };

inline constexpr std::array kSimCameraPresetNames{
    common::EnumName<SimCameraPreset>{SimCameraPreset::kRealistic, "realistic"},
    common::EnumName<SimCameraPreset>{SimCameraPreset::kIdeal, "ideal"},
};

// "ideal" or "realistic"; throws std::invalid_argument naming both otherwise.
SimCameraPreset parseSimCameraPreset(const std::string& name);
std::string toString(SimCameraPreset preset);

// Sets the realism options of `options` (sensor response and non-idealities,
// glare, motion blur, eye gain, scene rendering) to the preset's; size, seed,
// exposure range, lamps, rectification and pose error options are kept.
void applySimCameraPreset(SimCameraPreset preset, SimStereoCameraOptions* options);

// The realistic preset's effects, each of which can be taken back alone, to
// tell which one a result turns on: glare, motion_blur, companding,
// fixed_pattern (PRNU, DSNU, dark current and the eyes' gain difference),
// indirect_light, weak_textures, feature_delays (shutter and gain apart),
// command_jitter, eye_phase (the right eye a frame late), flicker (the lamps'
// mains flicker), gloss (specular materials).
const std::vector<std::string>& simCameraEffects();
// Sets `effect`'s options of `options` back to the ideal preset's; throws
// std::invalid_argument naming the known effects when `effect` is none of them.
void withoutSimCameraEffect(const std::string& effect, SimStereoCameraOptions* options);

}  // namespace hdr_stereo::camera
