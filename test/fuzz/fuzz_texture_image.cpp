// libFuzzer target: a scene's texture image file, as camera_node reads it
// (sim::readTextureImage: regular file, size bound, PNG IHDR / JPEG SOF
// header, the scene memory budget; then sim::decodeTextureImage). Any input
// must be read or refused with a SceneError; an image OpenCV decodes must
// have exactly the size its header gave (else the budget was charged with a
// wrong size). Images over 2^20 pixels are not decoded here (time, RSS).
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "hdr_stereo/common/image_header.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/surface_texture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // The input as a file (the path camera_node reads), removed at exit.
  static const std::string path = [] {
    static std::string name = "fuzz_texture_" + std::to_string(::getpid()) + ".img";
    std::atexit([] { std::remove(name.c_str()); });
    return name;
  }();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  hdr_stereo::sim::EncodedTexture encoded;
  try {
    encoded = hdr_stereo::sim::readTextureImage(path);
  } catch (const hdr_stereo::sim::SceneError&) {
    return 0;
  }
  if (encoded.bytes.size() != size) __builtin_trap();
  if (static_cast<std::uint64_t>(encoded.size.width) * encoded.size.height > (1u << 20)) return 0;
  // The check itself: OpenCV's decoder against the header's size.
  const cv::Mat buffer(1, static_cast<int>(size), CV_8U, const_cast<uint8_t*>(data));
  cv::Mat image;
  try {
    image = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    return 0;
  }
  if (!image.empty() && image.size() != encoded.size) __builtin_trap();
  try {
    hdr_stereo::sim::decodeTextureImage(encoded, path);
  } catch (const hdr_stereo::sim::SceneError&) {
  }
  return 0;
}
