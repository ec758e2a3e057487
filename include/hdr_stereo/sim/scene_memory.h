#pragma once

// The memory a scene will take once rendered (textures, their mip pyramids,
// light maps), estimated from the parsed scene before anything is allocated,
// so that a valid but huge scene (large faces at a fine texel_m) is refused
// with the estimate instead of taking gigabytes and minutes.

#include <cstddef>

#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

// What a scene may take by default [bytes]: 1 GiB, ~6x the largest shipped scene (174 MiB).
constexpr std::size_t kSceneMemoryBudgetBytes = std::size_t{1} << 30;

// Bytes SceneRenderer allocates for `scene`: per face its albedo and the mip
// pyramid of its luminance (4/3 of a level), its light maps (one layer plus
// one per lamp), and the peak of the temporaries while one face is built.
// An image texture counts at the size its header gave at parse time
// (TextureSpec::image_size; 4096 x 4096 for a scene made in code without
// one), and its decoding (grey and float copies) as a temporary.
std::size_t estimateSceneMemoryBytes(const Scene& scene);

// Throws SceneError "<source>: the scene needs an estimated N MiB ..., more
// than the budget of M MiB" when the estimate exceeds `budget_bytes`.
void checkSceneMemory(const Scene& scene, const std::string& source_name,
                      std::size_t budget_bytes = kSceneMemoryBudgetBytes);

}  // namespace hdr_stereo::sim
