#include "hdr_stereo/common/image_header.h"

#include <cstring>

namespace hdr_stereo {

namespace {

constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::uint32_t kMaxSide = 0x7fffffffu;  // PNG's own limit; cv::Mat's int

std::uint32_t bigEndian(const std::string& bytes, std::size_t pos, int count) {
  std::uint32_t value = 0;
  for (int i = 0; i < count; ++i) {
    value = value << 8 | static_cast<unsigned char>(bytes[pos + static_cast<std::size_t>(i)]);
  }
  return value;
}

ImageHeader checkedSize(ImageHeader header, const std::string& name) {
  if (header.width == 0 || header.height == 0 || header.width > kMaxSide ||
      header.height > kMaxSide) {
    throw ImageHeaderError(name + ": its header gives the size " + std::to_string(header.width) +
                           " x " + std::to_string(header.height) +
                           " pixels (each side must be in [1, 2147483647])");
  }
  return header;
}

ImageHeader pngHeader(const std::string& bytes, const std::string& name) {
  // Signature, then the IHDR chunk: length 13, "IHDR", width, height (big-endian).
  if (bytes.size() < 8 + 8 + 8) throw ImageHeaderError(name + ": the PNG ends before its IHDR");
  if (bigEndian(bytes, 8, 4) != 13 || bytes.compare(12, 4, "IHDR") != 0) {
    throw ImageHeaderError(name + ": the PNG's first chunk is not an IHDR of 13 bytes");
  }
  ImageHeader header;
  header.format = ImageHeader::Format::kPng;
  header.width = bigEndian(bytes, 16, 4);
  header.height = bigEndian(bytes, 20, 4);
  return checkedSize(header, name);
}

bool isStartOfFrame(unsigned marker) {
  // SOF0..SOF15 without DHT (C4), JPG (C8) and DAC (CC).
  return marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
}

ImageHeader jpegHeader(const std::string& bytes, const std::string& name) {
  auto fail = [&](const std::string& why) { return ImageHeaderError(name + ": " + why); };
  std::size_t pos = 2;  // after SOI
  for (;;) {
    if (pos >= bytes.size()) throw fail("the JPEG ends before its frame header (SOF)");
    if (static_cast<unsigned char>(bytes[pos]) != 0xff) {
      throw fail("the JPEG has no marker at byte " + std::to_string(pos));
    }
    while (pos < bytes.size() && static_cast<unsigned char>(bytes[pos]) == 0xff) ++pos;  // fill
    if (pos >= bytes.size()) throw fail("the JPEG ends before its frame header (SOF)");
    const unsigned marker = static_cast<unsigned char>(bytes[pos++]);
    if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd8)) continue;  // no length
    if (marker == 0xd9 || marker == 0xda) {
      throw fail("the JPEG has no frame header (SOF) before its image data");
    }
    if (bytes.size() - pos < 2) throw fail("the JPEG ends inside a marker segment");
    const std::uint32_t length = bigEndian(bytes, pos, 2);
    if (length < 2 || bytes.size() - pos < length) {
      throw fail("the JPEG ends inside a marker segment (or its length is wrong)");
    }
    if (isStartOfFrame(marker)) {
      // Length, precision (1 byte), height, width.
      if (length < 7) throw fail("the JPEG's frame header is too short");
      ImageHeader header;
      header.format = ImageHeader::Format::kJpeg;
      header.height = bigEndian(bytes, pos + 3, 2);
      header.width = bigEndian(bytes, pos + 5, 2);
      return checkedSize(header, name);
    }
    pos += length;
  }
}

}  // namespace

ImageHeader readImageHeader(const std::string& bytes, const std::string& name) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kPngSignature, 8) == 0) {
    return pngHeader(bytes, name);
  }
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xff &&
      static_cast<unsigned char>(bytes[1]) == 0xd8 &&
      static_cast<unsigned char>(bytes[2]) == 0xff) {
    return jpegHeader(bytes, name);
  }
  throw ImageHeaderError(name + ": not a PNG or JPEG image (the only formats read)");
}

}  // namespace hdr_stereo
