#include "hdr_stereo/camera/dc1394_frame.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>

namespace hdr_stereo::camera {
namespace {

bool isSixteenBit(const std::string& coding) {
  return coding == "mono16" || coding == "raw16";
}

// Whether values said to have `bits` valid bits are aligned to the top of the
// 16 (as Point Grey's Y16 is, data depth 12 or not): a value above the range
// the depth allows, or every value's low 16 - bits bits clear.
bool msbAligned(const cv::Mat& values, int bits) {
  const uint32_t low_mask = (1u << (16 - bits)) - 1u;
  uint32_t low_bits = 0;
  bool any = false;
  for (int r = 0; r < values.rows; ++r) {
    const auto* in = values.ptr<uint16_t>(r);
    for (int c = 0; c < values.cols; ++c) {
      if ((in[c] >> bits) != 0) return true;
      low_bits |= in[c] & low_mask;
      any = any || in[c] != 0;
    }
  }
  return any && low_bits == 0;
}

// 16-bit values with `depth` valid bits, down to 8 bits: the top 8 valid bits.
cv::Mat toEightBit(const cv::Mat& values, int depth) {
  int bits = depth > 8 && depth <= 16 ? depth : 16;
  if (bits < 16 && msbAligned(values, bits)) bits = 16;
  // A shift truncates, as the camera's own 8-bit modes do (convertTo would round).
  cv::Mat shifted(values.size(), CV_8UC1);
  for (int r = 0; r < values.rows; ++r) {
    const auto* in = values.ptr<uint16_t>(r);
    auto* out = shifted.ptr<uint8_t>(r);
    for (int c = 0; c < values.cols; ++c) {
      out[c] = static_cast<uint8_t>(std::min<int>(in[c] >> (bits - 8), 255));
    }
  }
  return shifted;
}

cv::Mat greyOf(const cv::Mat& mosaic, const std::string& bayer) {
  return bayer.empty() ? mosaic : demosaicToGrey(mosaic, bayer);
}

}  // namespace

cv::Mat assembleDc1394Pixels(const cv::Mat& bytes, bool little_endian) {
  cv::Mat values(bytes.size(), CV_16UC1);
  for (int r = 0; r < bytes.rows; ++r) {
    const auto* in = bytes.ptr<cv::Vec2b>(r);
    auto* out = values.ptr<uint16_t>(r);
    for (int c = 0; c < bytes.cols; ++c) {
      out[c] = little_endian ? static_cast<uint16_t>(in[c][0] | (in[c][1] << 8))
                             : static_cast<uint16_t>((in[c][0] << 8) | in[c][1]);
    }
  }
  return values;
}

cv::Mat demosaicToGrey(const cv::Mat& mosaic, const std::string& bayer) {
  // OpenCV names a pattern by the second row's second and third pixels:
  // IIDC's RGGB is OpenCV's BayerBG (as image_proc maps bayer_rggb8).
  int code = cv::COLOR_BayerBG2GRAY;
  if (bayer == "bggr") code = cv::COLOR_BayerRG2GRAY;
  if (bayer == "gbrg") code = cv::COLOR_BayerGR2GRAY;
  if (bayer == "grbg") code = cv::COLOR_BayerGB2GRAY;
  cv::Mat grey;
  cv::cvtColor(mosaic, grey, code);
  return grey;
}

namespace {

// The big-endian quadlet at `index` of the frame's first bytes, if it has them.
std::optional<uint32_t> embeddedQuadlet(const Dc1394Image& frame, int index) {
  if (index < 0 || frame.bytes.empty() ||
      frame.bytes.cols * frame.bytes.elemSize() < 4 * static_cast<size_t>(index + 1)) {
    return std::nullopt;
  }
  const uint8_t* q = frame.bytes.ptr<uint8_t>(0) + 4 * index;
  return (static_cast<uint32_t>(q[0]) << 24) | (static_cast<uint32_t>(q[1]) << 16) |
         (static_cast<uint32_t>(q[2]) << 8) | q[3];
}

}  // namespace

std::optional<Dc1394RawExposure> embeddedDc1394Exposure(const Dc1394Image& frame,
                                                        const Dc1394PixelFormat& format) {
  const auto gain = embeddedQuadlet(frame, format.embedded_gain_quadlet);
  const auto shutter = embeddedQuadlet(frame, format.embedded_shutter_quadlet);
  if (!gain || !shutter) return std::nullopt;
  Dc1394RawExposure raw;
  raw.gain = *gain & 0xfffu;
  raw.shutter = *shutter & 0xfffu;
  return raw;
}

std::optional<uint32_t> embeddedDc1394FrameCounter(const Dc1394Image& frame,
                                                   const Dc1394PixelFormat& format) {
  return embeddedQuadlet(frame, format.embedded_counter_quadlet);
}

bool decodeDc1394Grey(const Dc1394Image& frame, const Dc1394PixelFormat& format, cv::Mat* grey,
                      std::string* error) {
  const bool eight_bit = frame.coding == "mono8" || frame.coding == "raw8";
  if (!eight_bit && !isSixteenBit(frame.coding)) {
    *error = "frame has the colour coding " + frame.coding +
             "; use a mono8, mono16, raw8 or raw16 video mode";
    return false;
  }
  const int type = eight_bit ? CV_8UC1 : CV_8UC2;
  if (frame.bytes.empty() || frame.bytes.type() != type) {
    *error = "a " + frame.coding + " frame must hold " + (eight_bit ? "one byte" : "two bytes") +
             " per pixel";
    return false;
  }
  const cv::Mat mosaic =
      eight_bit
          ? frame.bytes
          : toEightBit(assembleDc1394Pixels(frame.bytes, format.little_endian), frame.data_depth);
  *grey = greyOf(mosaic, format.bayer);
  return true;
}

bool splitDc1394Stereo(const Dc1394Image& frame, const Dc1394PixelFormat& format, cv::Mat* high,
                       cv::Mat* low, std::string* error) {
  if (frame.bytes.empty() || frame.bytes.type() != CV_8UC2) {
    *error = "interleaved stereo needs 16-bit frames (two bytes per pixel, one per eye); got " +
             frame.coding;
    return false;
  }
  cv::Mat bytes[2];
  cv::split(frame.bytes, bytes);  // the byte sent first, then the second
  const cv::Mat& high_byte = format.little_endian ? bytes[1] : bytes[0];
  const cv::Mat& low_byte = format.little_endian ? bytes[0] : bytes[1];
  *high = greyOf(high_byte, format.bayer);
  *low = greyOf(low_byte, format.bayer);
  return true;
}

}  // namespace hdr_stereo::camera
