#pragma once

// Albedo textures of the scene's faces: fractal value noise with a feature
// scale and contrast (what stereo needs to match), or a grey image.

#include <opencv2/core.hpp>

#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo {
namespace sim {

// Texel size used for a face [m]: its texel_m, else from the texture scale.
double texelSize(const Quad& quad);

// Texels of a generated texture (or of an image texture resized to texel_m):
// the face's size over texelSize, each side in [2, 4096].
cv::Size textureSize(const Quad& quad);

// Reflectance 0..1 over the face: rows along edge_v, columns along edge_u.
// Throws SceneError when an image texture cannot be read.
cv::Mat1f makeAlbedoTexture(const Quad& quad);

}  // namespace sim
}  // namespace hdr_stereo
