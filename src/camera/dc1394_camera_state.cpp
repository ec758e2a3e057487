#include "hdr_stereo/camera/dc1394_camera_state.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace hdr_stereo::camera {
namespace {

std::string failed(const Dc1394Result& result) {
  return result.call + " failed: " + result.text;
}

// Takes a feature that changes the image's level out of the camera's hands:
// switched off where it can be, else held in manual at its present value.
bool quieten(Dc1394Device& device, Dc1394Feature feature, bool switch_off, std::string* error) {
  Dc1394FeatureInfo info;
  Dc1394Result result = device.featureInfo(feature, &info);
  if (!result.ok() || !info.available) return true;  // not fitted: nothing to reset
  if (switch_off && info.on_off_capable) {
    result = device.setFeaturePower(feature, false);
  } else if (info.manual_capable) {
    result = device.setFeatureMode(feature, true);
  } else {
    return true;
  }
  if (!result.ok()) *error = std::string(dc1394FeatureName(feature)) + ": " + failed(result);
  return result.ok();
}

std::string bayerFromTileMapping(uint32_t value) {
  std::string text;
  for (int shift = 24; shift >= 0; shift -= 8) {
    text += static_cast<char>(std::tolower(static_cast<int>((value >> shift) & 0xff)));
  }
  for (const char* pattern : {"rggb", "gbrg", "grbg", "bggr"}) {
    if (text == pattern) return text;
  }
  return "";  // "yyyy" (grey) or not a Point Grey camera
}

}  // namespace

bool resetDc1394CameraState(Dc1394Device& device, const Dc1394Options& options,
                            std::string* error) {
  // A camera left transmitting fills the ring before we want frames.
  Dc1394Result result = device.setTransmission(false);
  if (!result.ok()) {
    *error = failed(result);
    return false;
  }
  if (options.load_factory_defaults) {
    // Settings saved in a user channel and loaded at power-up do not carry
    // over. Cameras without memory channels refuse; nothing to undo then.
    device.loadMemoryChannel(0);
  }
  Dc1394Trigger trigger;
  trigger.on = options.external_trigger;
  trigger.source = options.trigger_source;
  trigger.rising = options.trigger_rising_edge;
  if (options.external_trigger) {
    // The source register exists only on cameras with source selection
    // (IIDC 1.31); the others take their one input, and refuse the write.
    std::vector<int> sources;
    result = device.triggerSources(&sources);
    trigger.select_source = result.ok() && !sources.empty();
    if (trigger.select_source &&
        std::find(sources.begin(), sources.end(), options.trigger_source) == sources.end()) {
      std::string inputs;
      for (const int s : sources) inputs += (inputs.empty() ? "" : ", ") + std::to_string(s);
      *error = "external trigger: trigger_source " + std::to_string(options.trigger_source) +
               " is not one of the camera's inputs (" + inputs + ")";
      return false;
    }
    if (!trigger.select_source && options.trigger_source != 0) {
      *error = "external trigger: trigger_source " + std::to_string(options.trigger_source) +
               " asked for, but the camera has no source selection (its one input is 0)";
      return false;
    }
  }
  result = device.setTrigger(trigger);
  // A trigger left on waits for edges that never come; a camera without a
  // trigger refuses to switch it off, which is fine.
  if (!result.ok() && options.external_trigger) {
    *error = "external trigger: " + failed(result);
    return false;
  }
  // Memory channel 0 is "auto everything" on Point Grey cameras: every
  // feature that moves the level or the texture leaves the camera's hands.
  return quieten(device, Dc1394Feature::kExposure, true, error) &&
         quieten(device, Dc1394Feature::kGamma, true, error) &&
         quieten(device, Dc1394Feature::kBrightness, false, error) &&
         quieten(device, Dc1394Feature::kWhiteBalance, false, error) &&
         quieten(device, Dc1394Feature::kSharpness, false, error);
}

bool readDc1394PixelFormat(Dc1394Device& device, const Dc1394Options& options,
                           Dc1394PixelFormat* format, std::string* error) {
  *format = Dc1394PixelFormat();
  uint32_t value = 0;
  // Other vendors' cameras may have other registers at these offsets.
  const bool point_grey = device.vendorId() == kDc1394PointGreyVendorId;
  // libdc1394 takes every camera as big-endian: where Point Grey's register
  // says otherwise, make it so, and believe what it then reads.
  if (point_grey && device.readRegister(kDc1394ImageDataFormatRegister, &value).ok() &&
      (value & kDc1394RegisterPresent) != 0) {
    if ((value & 1u) == 0) {
      device.writeRegister(kDc1394ImageDataFormatRegister, kDc1394RegisterPresent | 1u);
      const Dc1394Result read = device.readRegister(kDc1394ImageDataFormatRegister, &value);
      if (!read.ok()) {
        *error = "IMAGE_DATA_FORMAT (0x1048): " + failed(read);
        return false;
      }
    }
    format->little_endian = (value & 1u) == 0;
  }
  // Embedded SHUTTER and GAIN say which exposure each frame had, whatever the
  // delays. Only those two (the quadlets overwrite the first pixels).
  if (point_grey && options.embedded_frame_info && !format->little_endian &&
      device.readRegister(kDc1394FrameInfoRegister, &value).ok() &&
      (value & kDc1394RegisterPresent) != 0) {
    device.writeRegister(kDc1394FrameInfoRegister, kDc1394RegisterPresent | kDc1394EmbedGain |
                                                       kDc1394EmbedShutter |
                                                       kDc1394EmbedFrameCounter);
    if (device.readRegister(kDc1394FrameInfoRegister, &value).ok() &&
        (value & (kDc1394EmbedGain | kDc1394EmbedShutter)) ==
            (kDc1394EmbedGain | kDc1394EmbedShutter)) {
      // A quadlet's place: how many enabled items come before it.
      auto place = [&](uint32_t bit) {
        int before = 0;
        for (uint32_t b = 1; b < bit; b <<= 1) before += (value & b) != 0 ? 1 : 0;
        return before;
      };
      format->embedded_gain_quadlet = place(kDc1394EmbedGain);
      format->embedded_shutter_quadlet = place(kDc1394EmbedShutter);
      if ((value & kDc1394EmbedFrameCounter) != 0) {
        format->embedded_counter_quadlet = place(kDc1394EmbedFrameCounter);
      }
    }
  }
  if (options.bayer_pattern == "none") return true;
  if (options.bayer_pattern != "auto") {
    format->bayer = options.bayer_pattern;
    return true;
  }
  if (point_grey && device.readRegister(kDc1394BayerTileMappingRegister, &value).ok()) {
    format->bayer = bayerFromTileMapping(value);
    if (!format->bayer.empty()) return true;
  }
  const bool format7 = options.video_mode.rfind("format7_", 0) == 0;
  if (format7 && options.format7_color_coding.rfind("raw", 0) == 0) {
    std::string pattern;
    if (device.format7ColorFilter(options.video_mode, &pattern).ok()) format->bayer = pattern;
  }
  return true;
}

}  // namespace hdr_stereo::camera
