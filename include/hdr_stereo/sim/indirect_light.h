#pragma once

// One bounce of indirect light, computed at scene load into the light maps: a
// sunlit floor inside a door lights the walls and ceiling around it, a
// lamp-lit wall lights the room. Without it, interiors are lit only by what
// reaches them directly (the scenes' hand-set "bounce" ambients stood in).
//
// Gathering by hemicubes: each face is cut into patches; from each patch
// centre the scene is rasterised onto the five faces of a hemicube around the
// normal, and irradiance E = sum L cos(theta) d(omega) over the pixels, with L
// the luminance of the surface seen there after the direct lighting
// (albedo x E_direct / pi, or an emitter's luminance). Sky seen through the
// hemicube is not counted again (the sky light already is). One layer per
// lamp, so that a lamp schedule still only re-weights layers.

#include <vector>

#include "hdr_stereo/sim/light_maps.h"
#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

struct IndirectLightOptions {
  double patch_m = 0.5;       // receiver patch size [m]
  int max_patches_side = 12;  // per face edge (large faces get larger patches)
  int hemicube_side = 32;     // pixels across the hemicube's top face
};

// Adds one bounce to `maps` (from computeLightMaps(scene)); `mean_albedo` per
// quad is the reflectance of its texture (emitters: ignored).
void addIndirectLight(const Scene& scene, const std::vector<double>& mean_albedo,
                      const IndirectLightOptions& options, std::vector<FaceLightMap>* maps);

}  // namespace hdr_stereo::sim
