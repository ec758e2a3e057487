#include "hdr_stereo/camera/dc1394_options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hdr_stereo::camera {
namespace {

// The IIDC mono video modes (the backend hands grey images to the matcher), the
// eight Format7 modes and the YUV422 modes of interleaved stereo heads, named as
// camera1394 names them.
const std::vector<std::string>& videoModeNames() {
  static const std::vector<std::string> names = {
      "640x480_mono8", "640x480_mono16", "800x600_mono8", "800x600_mono16", "1024x768_mono8",
      "1024x768_mono16", "1280x960_mono8", "1280x960_mono16", "1600x1200_mono8", "1600x1200_mono16",
      "format7_mode0", "format7_mode1", "format7_mode2", "format7_mode3", "format7_mode4",
      "format7_mode5", "format7_mode6", "format7_mode7",
      // 16-bit YUV422 modes carry interleaved stereo on some stereo heads (e.g.
      // Videre's); only with interleaved = true.
      "320x240_yuv422", "640x480_yuv422", "800x600_yuv422", "1024x768_yuv422", "1280x960_yuv422"};
  return names;
}

bool isFormat7(const std::string& mode) {
  return mode.rfind("format7_", 0) == 0;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

}  // namespace

std::vector<std::string> dc1394VideoModeNames() {
  return videoModeNames();
}

std::optional<uint64_t> parseDc1394Guid(const std::string& text) {
  std::string digits = text;
  if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
    digits = digits.substr(2);
  }
  if (digits.empty() || digits.size() > 16) return std::nullopt;
  uint64_t guid = 0;
  for (const char c : digits) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
    const int value = std::isdigit(static_cast<unsigned char>(c))
                          ? c - '0'
                          : std::tolower(static_cast<unsigned char>(c)) - 'a' + 10;
    guid = (guid << 4) | static_cast<uint64_t>(value);
  }
  return guid;
}

std::string formatDc1394Guid(uint64_t guid) {
  char text[19];
  std::snprintf(text, sizeof(text), "0x%016llx", static_cast<unsigned long long>(guid));
  return text;
}

std::string Dc1394Options::validate() const {
  std::ostringstream error;
  auto checkGuid = [&](const char* name, const std::string& value) {
    if (!parseDc1394Guid(value)) {
      error << name << " '" << value << "' is not a GUID (1 to 16 hex digits, 0x optional)";
      return false;
    }
    return true;
  };
  if (interleaved) {
    if (!checkGuid("guid", guid)) return error.str();
    if (!left_guid.empty() || !right_guid.empty()) {
      return "interleaved = true takes one guid; left_guid and right_guid must be empty";
    }
  } else {
    if (!guid.empty()) {
      return "guid '" + guid +
             "' names one interleaved stereo device: set interleaved = true, or give "
             "left_guid and right_guid for two cameras";
    }
    if (!checkGuid("left_guid", left_guid) || !checkGuid("right_guid", right_guid)) {
      return error.str();
    }
    if (*parseDc1394Guid(left_guid) == *parseDc1394Guid(right_guid)) {
      return "left_guid and right_guid name the same camera (" + left_guid + ")";
    }
  }
  const auto& modes = videoModeNames();
  if (std::find(modes.begin(), modes.end(), video_mode) == modes.end()) {
    return "video_mode '" + video_mode + "' is not one of: " + join(modes);
  }
  const bool format7 = isFormat7(video_mode);
  if (format7) {
    if (!(frame_rate > 0.0 && frame_rate <= 240.0)) {
      error << "frame_rate " << frame_rate << " Hz is outside (0, 240] Hz";
      return error.str();
    }
    const std::vector<std::string> codings = {"mono8", "mono16", "raw8", "raw16"};
    if (std::find(codings.begin(), codings.end(), format7_color_coding) == codings.end()) {
      return "format7_color_coding '" + format7_color_coding + "' is not one of: " + join(codings);
    }
    if (format7_packet_size < 0 || format7_packet_size > 8192) {
      error << "format7_packet_size " << format7_packet_size
            << " is outside [0, 8192] bytes (0: auto, from frame_rate and the bus bandwidth)";
      return error.str();
    }
    if (format7_roi.left < 0 || format7_roi.top < 0 || format7_roi.width < 0 ||
        format7_roi.height < 0 || format7_roi.width > 8192 || format7_roi.height > 8192) {
      return "format7_roi must have left, top >= 0 and width, height in [0, 8192] "
             "pixels (0: full sensor)";
    }
  } else {
    const double rates[] = {1.875, 3.75, 7.5, 15.0, 30.0, 60.0, 120.0, 240.0};
    if (std::none_of(std::begin(rates), std::end(rates),
                     [&](double r) { return std::abs(r - frame_rate) < 1e-6; })) {
      error << "frame_rate " << frame_rate
            << " Hz is not an IIDC rate: 1.875, 3.75, 7.5, 15, 30, 60, 120 or 240 Hz "
               "(any rate in (0, 240] needs a format7 video_mode)";
      return error.str();
    }
  }
  const bool yuv422 = video_mode.find("yuv422") != std::string::npos;
  if (yuv422 && !interleaved) {
    return "video_mode '" + video_mode +
           "' is a colour mode, usable only for interleaved stereo (interleaved = true); "
           "use a mono8 or mono16 mode";
  }
  const bool sixteen_bit = format7 ? format7_color_coding.find("16") != std::string::npos
                                   : yuv422 || video_mode.find("mono16") != std::string::npos;
  if (interleaved && !sixteen_bit) {
    return "interleaved stereo needs 16-bit pixels: video_mode '" + video_mode + "'" +
           (format7 ? " with format7_color_coding '" + format7_color_coding + "'" : "") +
           " is 8-bit (use a mono16 or yuv422 mode, or format7 with mono16 or raw16)";
  }
  if (iso_speed != 100 && iso_speed != 200 && iso_speed != 400 && iso_speed != 800) {
    error << "iso_speed " << iso_speed << " is not 100, 200, 400 or 800 Mb/s";
    return error.str();
  }
  if (dma_buffers < 1 || dma_buffers > 32) {
    error << "dma_buffers " << dma_buffers << " is outside [1, 32] frames";
    return error.str();
  }
  if (max_consecutive_failures < 1 || max_consecutive_failures > 1000) {
    error << "max_consecutive_failures " << max_consecutive_failures << " is outside [1, 1000]";
    return error.str();
  }
  if (!(retry_period_s >= 0.1 && retry_period_s <= 60.0)) {
    error << "retry_period_s " << retry_period_s << " is outside [0.1, 60] s";
    return error.str();
  }
  if (shutter_delay_frames < 0 || shutter_delay_frames > 30) {
    error << "shutter_delay_frames " << shutter_delay_frames << " is outside [0, 30] frames";
    return error.str();
  }
  if (gain_delay_frames < 0 || gain_delay_frames > 30) {
    error << "gain_delay_frames " << gain_delay_frames << " is outside [0, 30] frames";
    return error.str();
  }
  if (trigger_source < 0 || trigger_source > 3) {
    error << "trigger_source " << trigger_source << " is outside [0, 3]";
    return error.str();
  }
  const std::vector<std::string> patterns = {"auto", "none", "rggb", "gbrg", "grbg", "bggr"};
  if (std::find(patterns.begin(), patterns.end(), bayer_pattern) == patterns.end()) {
    return "bayer_pattern '" + bayer_pattern + "' is not one of: " + join(patterns);
  }
  if (!(raw_shutter_min_s > 0.0 && raw_shutter_min_s <= 1.0)) {
    error << "raw_shutter_min_s " << raw_shutter_min_s << " is outside (0, 1] s";
    return error.str();
  }
  if (!(raw_shutter_max_s == 0.0 ||
        (raw_shutter_max_s > raw_shutter_min_s && raw_shutter_max_s <= 10.0))) {
    error << "raw_shutter_max_s " << raw_shutter_max_s
          << " must be 0 (one frame period) or in (raw_shutter_min_s, 10] s";
    return error.str();
  }
  if (!(raw_gain_min_db >= -20.0 && raw_gain_max_db > raw_gain_min_db && raw_gain_max_db <= 60.0)) {
    error << "raw gain range [" << raw_gain_min_db << ", " << raw_gain_max_db
          << "] dB must satisfy -20 <= raw_gain_min_db < raw_gain_max_db <= 60";
    return error.str();
  }
  if (model) {
    const std::string model_error = model->validate();
    if (!model_error.empty()) return "model: " + model_error;
  }
  return "";
}

}  // namespace hdr_stereo::camera
