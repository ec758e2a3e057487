#pragma once

// Albedo textures of the scene's faces: fractal value noise with a feature
// scale and contrast (what stereo needs to match), or a grey image.

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>

#include "hdr_stereo/sim/scene.h"
#include "hdr_stereo/sim/scene_memory.h"

namespace hdr_stereo::sim {

// Texel size used for a face [m]: its texel_m, else from the texture scale.
double texelSize(const Quad& quad);

// Texels of a generated texture (or of an image texture resized to texel_m):
// the face's size over texelSize, each side in [2, 4096].
cv::Size textureSize(const Quad& quad);

// The largest texture image file read [bytes]: 1/16 of the scene memory budget
// (the encoded bytes are held while the image is decoded).
constexpr std::size_t kMaxTextureFileBytes = kSceneMemoryBudgetBytes / 16;

// Bytes the decoding of an image of `size` takes at its peak: the 8-bit grey
// image and its float albedo.
std::size_t textureDecodeBytes(const cv::Size& size);

// A texture image as read from its file, not decoded yet.
struct EncodedTexture {
  std::string bytes;  // the file's contents
  cv::Size size;      // what they decode to, from the PNG or JPEG header
};

// Reads the texture image at `path`: a regular file (a FIFO, device or folder
// is refused by name, without blocking) of at most kMaxTextureFileBytes, a
// PNG or JPEG whose header's size decodes within the scene memory budget.
// Throws SceneError naming the file and what is wrong.
EncodedTexture readTextureImage(const std::string& path);

// The grey image `encoded` holds, decoded (OpenCV) only after its header's
// size was checked; throws SceneError naming `path` when it does not decode
// to that size.
cv::Mat decodeTextureImage(const EncodedTexture& encoded, const std::string& path);

// Reflectance 0..1 over the face: rows along edge_v, columns along edge_u.
// Throws SceneError when an image texture cannot be read, or its size is no
// longer the one the scene was parsed (and its memory estimated) with.
cv::Mat1f makeAlbedoTexture(const Quad& quad);

}  // namespace hdr_stereo::sim
