#include "hdr_stereo/sim/surface_texture.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hdr_stereo/common/image_header.h"
#include "hdr_stereo/common/regular_file.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo::sim {

namespace {
constexpr int kMaxTextureSide = 4096;
constexpr double kMinTexelM = 0.004;
constexpr double kMaxTexelM = 0.25;

// sRGB-coded grey to linear reflectance.
float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Sum of octaves of bicubically interpolated random lattices, normalised to
// zero mean and unit standard deviation.
cv::Mat1f fractalNoise(const cv::Size& size, double texels_per_feature, uint32_t seed) {
  cv::RNG rng(seed * 2654435761u + 1u);
  cv::Mat1f sum(size, 0.0f);
  double amplitude = 1.0;
  for (double spacing = texels_per_feature; spacing >= 1.5; spacing /= 2.0, amplitude *= 0.55) {
    const int cells_u = static_cast<int>(std::ceil(size.width / spacing)) + 3;
    const int cells_v = static_cast<int>(std::ceil(size.height / spacing)) + 3;
    cv::Mat1f lattice(cells_v, cells_u);
    rng.fill(lattice, cv::RNG::UNIFORM, -1.0, 1.0);
    cv::Mat1f octave;
    // Upsample the lattice, then crop so that one cell is `spacing` texels.
    const cv::Size up(static_cast<int>(std::ceil(cells_u * spacing)),
                      static_cast<int>(std::ceil(cells_v * spacing)));
    cv::resize(lattice, octave, up, 0, 0, cv::INTER_CUBIC);
    const int ou = static_cast<int>(spacing), ov = static_cast<int>(spacing);
    sum += amplitude *
           octave(cv::Rect(std::min(ou, up.width - size.width),
                           std::min(ov, up.height - size.height), size.width, size.height));
    if (spacing < 3.0) break;
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(sum, mean, stddev);
  sum -= mean[0];
  if (stddev[0] > 1e-9) sum /= stddev[0];
  return sum;
}

}  // namespace

cv::Size textureSize(const Quad& quad) {
  const double texel = texelSize(quad);
  const int w =
      std::clamp(static_cast<int>(std::ceil(quad.edge_u.norm() / texel)), 2, kMaxTextureSide);
  const int h =
      std::clamp(static_cast<int>(std::ceil(quad.edge_v.norm() / texel)), 2, kMaxTextureSide);
  return {w, h};
}

double texelSize(const Quad& quad) {
  if (quad.texel_m > 0.0) return quad.texel_m;
  if (quad.texture.kind == TextureSpec::Kind::kImage) return 0.0;  // the image's own
  return std::clamp(quad.texture.scale_m / 6.0, kMinTexelM, kMaxTexelM);
}

std::size_t textureDecodeBytes(const cv::Size& size) {
  return static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height) *
         (1 + sizeof(float));
}

EncodedTexture readTextureImage(const std::string& path) {
  EncodedTexture encoded;
  try {
    encoded.bytes = readRegularFile(path, kMaxTextureFileBytes, "texture image");
    const ImageHeader header = readImageHeader(encoded.bytes, "texture image '" + path + "'");
    // Each side < 2^31 (readImageHeader): the product fits in 64 bits.
    const std::uint64_t pixels = std::uint64_t{header.width} * header.height;
    if (header.width > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
        header.height > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
        pixels * (1 + sizeof(float)) > kSceneMemoryBudgetBytes) {
      throw SceneError("texture image '" + path + "': its header gives " +
                       std::to_string(header.width) + " x " + std::to_string(header.height) +
                       " pixels, which take " + std::to_string(pixels * (1 + sizeof(float)) >> 20) +
                       " MiB to decode, more than the scene memory budget of " +
                       std::to_string(kSceneMemoryBudgetBytes >> 20) + " MiB");
    }
    encoded.size = cv::Size(static_cast<int>(header.width), static_cast<int>(header.height));
  } catch (const FileReadError& error) {
    throw SceneError(error.what());
  } catch (const ImageHeaderError& error) {
    throw SceneError(error.what());
  }
  return encoded;
}

cv::Mat decodeTextureImage(const EncodedTexture& encoded, const std::string& path) {
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(encoded.bytes.size()), CV_8U,
                         const_cast<char*>(encoded.bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& error) {
    throw SceneError("texture image '" + path + "': cannot decode it: " + error.what());
  }
  if (image.empty()) throw SceneError("texture image '" + path + "': cannot decode it");
  if (image.size() != encoded.size) {
    throw SceneError("texture image '" + path + "': decoded to " + std::to_string(image.cols) +
                     " x " + std::to_string(image.rows) + " pixels, its header gives " +
                     std::to_string(encoded.size.width) + " x " +
                     std::to_string(encoded.size.height));
  }
  return image;
}

cv::Mat1f makeAlbedoTexture(const Quad& quad) {
  const TextureSpec& spec = quad.texture;
  if (spec.kind == TextureSpec::Kind::kImage) {
    const EncodedTexture encoded = readTextureImage(spec.image_path);
    if (!spec.image_size.empty() && encoded.size != spec.image_size) {
      throw SceneError("texture image '" + spec.image_path + "': it is now " +
                       std::to_string(encoded.size.width) + " x " +
                       std::to_string(encoded.size.height) + " pixels, " +
                       std::to_string(spec.image_size.width) + " x " +
                       std::to_string(spec.image_size.height) +
                       " when the scene was parsed and its memory estimated");
    }
    const cv::Mat image = decodeTextureImage(encoded, spec.image_path);
    cv::Mat1f albedo;
    image.convertTo(albedo, CV_32F, 1.0 / 255.0);
    for (auto& value : albedo) {
      value = static_cast<float>(spec.albedo_min +
                                 (spec.albedo_max - spec.albedo_min) * srgbToLinear(value));
    }
    if (quad.texel_m > 0.0) {
      cv::Mat1f resized;
      cv::resize(albedo, resized, textureSize(quad), 0, 0, cv::INTER_AREA);
      return resized;
    }
    return albedo;
  }
  const cv::Size size = textureSize(quad);
  if (spec.contrast <= 0.0) return cv::Mat1f(size, static_cast<float>(spec.albedo));
  const double texel = quad.edge_u.norm() / size.width;
  cv::Mat1f noise = fractalNoise(size, spec.scale_m / texel, quad.texture_seed);
  cv::Mat1f albedo(size);
  // +-2 standard deviations of the noise reach +-contrast.
  for (int i = 0; i < static_cast<int>(albedo.total()); ++i) {
    const double n = std::clamp(noise(i) / 2.0, -1.0, 1.0);
    albedo(i) = static_cast<float>(std::clamp(spec.albedo * (1.0 + spec.contrast * n), 0.0, 1.0));
  }
  return albedo;
}

}  // namespace hdr_stereo::sim
