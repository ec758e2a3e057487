#pragma once

// Configuration of the libdc1394 (IIDC over FireWire) backend. Every field is
// declared once here with its unit and allowed values; validate() is the one
// place that checks them, so camera_node can reject bad parameters at start.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo::camera {

// Format7 region of interest [pixels]; width or height 0 means the full sensor.
struct Dc1394Roi {
  int left = 0;
  int top = 0;
  int width = 0;
  int height = 0;
};

struct Dc1394Options {
  // Either two cameras, one per eye, by GUID (16 hex digits, "0x" optional) ...
  std::string left_guid;
  std::string right_guid;
  // ... or one stereo device (e.g. a Bumblebee) with interleaved = true: each
  // 16-bit pixel carries one byte per eye, split by dc1394_deinterlace_stereo_frames.
  std::string guid;
  bool interleaved = false;
  // Interleaved devices: whether the first byte of each pixel, in the IIDC
  // (big-endian) byte order the backend puts Point Grey cameras in through
  // their IMAGE_DATA_FORMAT register, is the left eye. A Bumblebee2 sends the
  // left eye first in that order (Point Grey's reference code runs it
  // little-endian and so takes the first image as the right one). Check yours
  // by covering the left lens (doc/dc1394.md, hardware check).
  bool interleaved_first_is_left = true;

  // camera1394's names: "640x480_mono8", "1024x768_mono16", "format7_mode0", ...
  // (dc1394VideoModeNames() lists them). Interleaved stereo needs a 16-bit mode
  // (mono16, yuv422, or Format7 mono16/raw16); yuv422 only for interleaved stereo.
  std::string video_mode = "640x480_mono8";
  // [Hz]. Standard modes: one of 1.875, 3.75, 7.5, 15, 30, 60, 120, 240.
  // Format7: any rate in (0, 240], set through the FRAME_RATE feature where fitted.
  double frame_rate = 30.0;
  Dc1394Roi format7_roi;
  // Format7 pixel coding: "mono8", "mono16", "raw8" (a colour sensor's mosaic)
  // or "raw16" (interleaved stereo, or a deep mosaic).
  std::string format7_color_coding = "mono8";
  // Format7 bytes per isochronous packet (camera1394's name): 0 = auto, the
  // smallest packet that carries frame_rate, checked against the bus's
  // bandwidth for all cameras of the pair (dc1394_format7.h); else this size,
  // a multiple of the camera's packet unit, at most 8192 bytes.
  int format7_packet_size = 0;
  // [Mb/s]: 100, 200, 400 or 800 (800 switches to 1394b: a Bumblebee XB3 pair
  // of eyes at 1280x960 needs it).
  int iso_speed = 400;
  int dma_buffers = 4;  // capture ring [frames], 1..32

  // Consecutive failed captures after which the device is closed and reopened.
  int max_consecutive_failures = 5;  // 1..1000
  // Least time between attempts to open an absent or lost camera [s], 0.1..60.
  double retry_period_s = 1.0;
  // Frames from an exposure command until frames show it, counted from the
  // frame the command followed (its stamp: the clock the exposure scheduler
  // counts on too), one count per feature, as many sensors take shutter and
  // gain on different frames. 0..30.
  int shutter_delay_frames = 2;
  int gain_delay_frames = 2;
  // Measure both delays on the first opening (Dc1394DelayMeasurement: about
  // 4 x (2 x the larger delay + 6) frames of steps) and use what was measured;
  // the configured delays stay where the scene did not let the level move.
  bool measure_response_delay = true;

  // External trigger (IIDC mode 0) instead of free running: recommended for
  // two cameras, which then expose on the same edge. Source 0..3.
  bool external_trigger = false;
  int trigger_source = 0;
  bool trigger_rising_edge = true;

  // Colour filter of the sensor: "auto" (Point Grey's BAYER_TILE_MAPPING
  // register, else Format7's colour filter for raw codings), "none" (grey
  // sensor), or "rggb", "gbrg", "grbg", "bggr". Mosaics are demosaiced before
  // they are made grey, so the matcher never sees the filter pattern.
  std::string bayer_pattern = "auto";

  // Point Grey cameras: embed SHUTTER and GAIN in each frame's first pixels
  // (FRAME_INFO, 0x12F8) and take each frame's exposure from them.
  bool embedded_frame_info = true;

  // Load memory channel 0 (factory defaults) on opening, so that settings
  // another program saved in the camera do not carry over.
  bool load_factory_defaults = true;

  // Cameras without absolute control: the register range [raw min, raw max] is
  // taken to span these units linearly. A shutter max of 0 means one frame period.
  double raw_shutter_min_s = 1e-5;
  double raw_shutter_max_s = 0.0;
  double raw_gain_min_db = 0.0;
  double raw_gain_max_db = 24.0;

  // Rectified model of the pair (from its calibration); unset: the reference
  // rig's model at the captured image size.
  std::optional<StereoCameraModel> model;

  // Empty when usable, else what is wrong, naming the field and its allowed values.
  std::string validate() const;
};

// Video mode names validate() accepts.
std::vector<std::string> dc1394VideoModeNames();

// "0x00b09d0100a1b2c3", "00b09d0100a1b2c3" or "b09d0100a1b2c3" (leading zeros may
// be dropped); nullopt when not 1..16 hex digits.
std::optional<uint64_t> parseDc1394Guid(const std::string& text);
// Always 16 digits with "0x", as errors and logs name cameras.
std::string formatDc1394Guid(uint64_t guid);

}  // namespace hdr_stereo::camera
