#pragma once

// Irradiance precomputed per face at scene load ("light maps"), one layer for
// all fixed lights (sun with cast shadows, sky with occlusion, ambient) and one
// per lamp, so that a lamp schedule only re-weights layers and a frame costs
// no lighting at all.

#include <opencv2/core.hpp>

#include <vector>

#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

struct FaceLightMap {
  cv::Mat1f fixed;  // illuminance [lux] from sun, sky and ambient; rows along edge_v
  // Per light index of a lamp: its illuminance when on; empty where it adds nothing.
  std::vector<cv::Mat1f> lamps;
  // Glossy faces only (TextureSpec::specular > 0): the sun's share of `fixed`
  // (direct, shadowed), which lights their specular lobe.
  cv::Mat1f sun;
};

// Texels of a face's light map: its size over lightmap_texel_m, each side in [2, 256].
cv::Size lightMapSize(const Quad& quad, double lightmap_texel_m);

// One entry per scene quad (emitters get empty maps).
std::vector<FaceLightMap> computeLightMaps(const Scene& scene);

}  // namespace hdr_stereo::sim
