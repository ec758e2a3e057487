#pragma once

// Decoding a frame as it came over the bus (Dc1394Image) into the 8-bit grey
// eyes the matcher takes: 16-bit values assembled in the byte order the camera
// really sends (Point Grey cameras can be little-endian, which libdc1394 never
// reports), deeper than 8 bits shifted by data_depth - 8 (a 12-bit value keeps
// its top 8 bits, not its top byte; a camera that reports depth 12 but
// aligns its values to the top of the 16 bits keeps its top byte), interleaved stereo split into
// its eyes by byte, and Bayer mosaics demosaiced before they are made grey.

#include <opencv2/core.hpp>

#include <optional>
#include <string>

#include "hdr_stereo/camera/dc1394_bus.h"

namespace hdr_stereo::camera {

// How one camera's pixels are laid out, as read from it on opening.
struct Dc1394PixelFormat {
  bool little_endian = false;  // 16-bit pixels arrive low byte first
  std::string bayer;           // "" for a grey sensor, else "rggb", "gbrg", "grbg" or "bggr"
  // Point Grey's embedded image information (FRAME_INFO, 0x12F8): the
  // frame's first bytes carry big-endian quadlets, these two the GAIN and
  // SHUTTER registers the frame was taken with; -1 when not embedded.
  int embedded_gain_quadlet = -1;
  int embedded_shutter_quadlet = -1;
  // The frame counter's quadlet (FRAME_INFO's frame counter), -1 when not
  // embedded: frames whose counter disagrees with their stamps are corrupt.
  int embedded_counter_quadlet = -1;
};

// The raw SHUTTER and GAIN register values (the low 12 bits of the embedded
// quadlets) a frame was taken with, where the camera embeds them.
struct Dc1394RawExposure {
  uint32_t shutter = 0;
  uint32_t gain = 0;
};
std::optional<Dc1394RawExposure> embeddedDc1394Exposure(const Dc1394Image& frame,
                                                        const Dc1394PixelFormat& format);

// The camera's frame counter embedded in the frame, where it is.
std::optional<uint32_t> embeddedDc1394FrameCounter(const Dc1394Image& frame,
                                                   const Dc1394PixelFormat& format);

// The 16-bit pixel values of a CV_8UC2 frame (CV_16UC1), in the camera's byte order.
cv::Mat assembleDc1394Pixels(const cv::Mat& bytes, bool little_endian);

// A grey image from a Bayer mosaic of that filter (cv::cvtColor's demosaicing).
cv::Mat demosaicToGrey(const cv::Mat& mosaic, const std::string& bayer);

// One camera's frame as CV_8UC1 grey. False with `error` for codings that are
// neither mono nor raw, or bytes that do not fit the coding.
bool decodeDc1394Grey(const Dc1394Image& frame, const Dc1394PixelFormat& format, cv::Mat* grey,
                      std::string* error);

// Interleaved stereo: the two eyes carried by each 16-bit pixel, as CV_8UC1
// grey. `high` is the eye in the high byte (the first one sent in IIDC
// big-endian order), `low` the other.
bool splitDc1394Stereo(const Dc1394Image& frame, const Dc1394PixelFormat& format, cv::Mat* high,
                       cv::Mat* low, std::string* error);

}  // namespace hdr_stereo::camera
