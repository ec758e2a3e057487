#pragma once

// The size an encoded image will decode to, read from its header alone, so
// that a small file that decodes to gigabytes (a PNG of 30000 x 30000) is
// refused before the decoder allocates. OpenCV 4.2 has no public header-only
// reader (cv::ImageDecoder is internal); PNG's IHDR and JPEG's SOF are small.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace hdr_stereo {

class ImageHeaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ImageHeader {
  enum class Format { kPng, kJpeg };
  Format format = Format::kPng;
  std::uint32_t width = 0;   // pixels
  std::uint32_t height = 0;  // pixels
};

// The format and size of the PNG or JPEG image in `bytes`: PNG from its IHDR
// (the first chunk, as libpng requires), JPEG from its first SOF marker (libjpeg
// refuses a second one). Throws ImageHeaderError "<name>: <why>" for any other
// format, a header cut short, a size of 0 or one beyond 2^31 - 1 per side.
ImageHeader readImageHeader(const std::string& bytes, const std::string& name);

}  // namespace hdr_stereo
