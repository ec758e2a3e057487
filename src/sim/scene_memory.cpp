#include "hdr_stereo/sim/scene_memory.h"

#include <algorithm>
#include <sstream>

#include "hdr_stereo/sim/light_maps.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/surface_texture.h"

namespace hdr_stereo::sim {

std::size_t estimateSceneMemoryBytes(const Scene& scene) {
  std::size_t lamps = 0;
  for (const Light& light : scene.lights) lamps += light.kind == Light::Kind::kLamp ? 1 : 0;
  constexpr std::size_t kFloat = sizeof(float);
  std::size_t total = 0;
  std::size_t largest_texture = 0;
  std::size_t largest_decode = 0;
  for (const Quad& quad : scene.quads) {
    const bool image = quad.texture.kind == TextureSpec::Kind::kImage;
    // An image's size as its header gave it at parse time (4096 x 4096 when
    // the scene was made in code without one).
    const cv::Size image_size =
        quad.texture.image_size.empty() ? cv::Size(4096, 4096) : quad.texture.image_size;
    const cv::Size texture = image && quad.texel_m <= 0.0 ? image_size : textureSize(quad);
    const std::size_t texels = static_cast<std::size_t>(texture.width) * texture.height;
    largest_texture = std::max(largest_texture, texels);
    // Decoding an image: its grey and float copies, beside the face's own.
    if (image) largest_decode = std::max(largest_decode, textureDecodeBytes(image_size));
    // Albedo, plus luminance with its mips (1 + 1/4 + 1/16 + ... < 4/3).
    total += texels * kFloat + texels * kFloat * 4 / 3;
    if (quad.emission_cd_m2 <= 0.0) {
      const cv::Size map = lightMapSize(quad, scene.lightmap_texel_m);
      total += static_cast<std::size_t>(map.width) * map.height * kFloat * (1 + lamps);
    }
  }
  // While one face is built: its noise octaves, the irradiance upsampled to
  // the texture and the product (three more texture-sized images), or an
  // image being decoded.
  return total + std::max(3 * largest_texture * kFloat, largest_decode);
}

void checkSceneMemory(const Scene& scene, const std::string& source_name,
                      std::size_t budget_bytes) {
  const std::size_t estimate = estimateSceneMemoryBytes(scene);
  if (estimate <= budget_bytes) return;
  std::ostringstream message;
  message << source_name << ": the scene needs an estimated " << estimate / (1024 * 1024)
          << " MiB of textures and light maps (" << scene.quads.size()
          << " faces), more than the budget of " << budget_bytes / (1024 * 1024)
          << " MiB: use a coarser texel_m or lightmap_texel_m, or fewer or smaller faces";
  throw SceneError(message.str());
}

}  // namespace hdr_stereo::sim
