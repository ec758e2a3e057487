// The real Dc1394Bus: the only file that includes <dc1394/dc1394.h>. Each method
// is one libdc1394 call or a short fixed sequence of them, and reports the call
// that failed with dc1394_error_get_string's text; all decisions are the
// backend's (dc1394_open.cpp, dc1394_exposure.cpp, dc1394_stereo_camera.cpp).
#include <dc1394/dc1394.h>
#include <glob.h>
#include <poll.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "hdr_stereo/camera/dc1394_bus.h"

namespace hdr_stereo::camera {
namespace {

Dc1394Result check(dc1394error_t error, const char* call) {
  if (error == DC1394_SUCCESS) return Dc1394Result::success();
  const char* text = dc1394_error_get_string(error);
  return Dc1394Result::failure(call, text != nullptr ? text : "unknown libdc1394 error");
}

dc1394feature_t toDc1394(Dc1394Feature feature) {
  switch (feature) {
    case Dc1394Feature::kShutter:
      return DC1394_FEATURE_SHUTTER;
    case Dc1394Feature::kGain:
      return DC1394_FEATURE_GAIN;
    case Dc1394Feature::kIris:
      return DC1394_FEATURE_IRIS;
    case Dc1394Feature::kExposure:
      return DC1394_FEATURE_EXPOSURE;
    case Dc1394Feature::kGamma:
      return DC1394_FEATURE_GAMMA;
    case Dc1394Feature::kBrightness:
      return DC1394_FEATURE_BRIGHTNESS;
    case Dc1394Feature::kWhiteBalance:
      return DC1394_FEATURE_WHITE_BALANCE;
    case Dc1394Feature::kSharpness:
      return DC1394_FEATURE_SHARPNESS;
    case Dc1394Feature::kFrameRate:
      return DC1394_FEATURE_FRAME_RATE;
  }
  return DC1394_FEATURE_SHUTTER;
}

const std::map<std::string, dc1394video_mode_t>& videoModes() {
  static const std::map<std::string, dc1394video_mode_t> modes = {
      {"640x480_mono8", DC1394_VIDEO_MODE_640x480_MONO8},
      {"640x480_mono16", DC1394_VIDEO_MODE_640x480_MONO16},
      {"800x600_mono8", DC1394_VIDEO_MODE_800x600_MONO8},
      {"800x600_mono16", DC1394_VIDEO_MODE_800x600_MONO16},
      {"1024x768_mono8", DC1394_VIDEO_MODE_1024x768_MONO8},
      {"1024x768_mono16", DC1394_VIDEO_MODE_1024x768_MONO16},
      {"1280x960_mono8", DC1394_VIDEO_MODE_1280x960_MONO8},
      {"1280x960_mono16", DC1394_VIDEO_MODE_1280x960_MONO16},
      {"1600x1200_mono8", DC1394_VIDEO_MODE_1600x1200_MONO8},
      {"1600x1200_mono16", DC1394_VIDEO_MODE_1600x1200_MONO16},
      {"format7_mode0", DC1394_VIDEO_MODE_FORMAT7_0},
      {"format7_mode1", DC1394_VIDEO_MODE_FORMAT7_1},
      {"format7_mode2", DC1394_VIDEO_MODE_FORMAT7_2},
      {"format7_mode3", DC1394_VIDEO_MODE_FORMAT7_3},
      {"format7_mode4", DC1394_VIDEO_MODE_FORMAT7_4},
      {"format7_mode5", DC1394_VIDEO_MODE_FORMAT7_5},
      {"format7_mode6", DC1394_VIDEO_MODE_FORMAT7_6},
      {"format7_mode7", DC1394_VIDEO_MODE_FORMAT7_7},
      {"320x240_yuv422", DC1394_VIDEO_MODE_320x240_YUV422},
      {"640x480_yuv422", DC1394_VIDEO_MODE_640x480_YUV422},
      {"800x600_yuv422", DC1394_VIDEO_MODE_800x600_YUV422},
      {"1024x768_yuv422", DC1394_VIDEO_MODE_1024x768_YUV422},
      {"1280x960_yuv422", DC1394_VIDEO_MODE_1280x960_YUV422}};
  return modes;
}

Dc1394Result videoModeOf(const std::string& name, dc1394video_mode_t* mode) {
  const auto found = videoModes().find(name);
  if (found == videoModes().end()) {
    return Dc1394Result::failure("dc1394_video_set_mode", "unknown video mode '" + name + "'");
  }
  *mode = found->second;
  return Dc1394Result::success();
}

// The frame's bytes as they came over the bus (CV_8UC2 for 16-bit pixels).
cv::Mat wrapFrame(const dc1394video_frame_t& frame, int bytes_per_pixel) {
  return cv::Mat(static_cast<int>(frame.size[1]), static_cast<int>(frame.size[0]),
                 bytes_per_pixel == 2 ? CV_8UC2 : CV_8UC1, frame.image,
                 frame.stride != 0 ? frame.stride : frame.size[0] * bytes_per_pixel);
}

const char* codingName(dc1394color_coding_t coding) {
  switch (coding) {
    case DC1394_COLOR_CODING_MONO8:
      return "mono8";
    case DC1394_COLOR_CODING_RAW8:
      return "raw8";
    case DC1394_COLOR_CODING_MONO16:
      return "mono16";
    case DC1394_COLOR_CODING_RAW16:
      return "raw16";
    case DC1394_COLOR_CODING_YUV422:
      return "yuv422";
    case DC1394_COLOR_CODING_YUV411:
      return "yuv411";
    case DC1394_COLOR_CODING_YUV444:
      return "yuv444";
    case DC1394_COLOR_CODING_RGB8:
      return "rgb8";
    default:
      return "a 16-bit signed or colour coding";
  }
}

Dc1394Result deinterlace(dc1394video_frame_t* in, cv::Mat* stacked) {
  dc1394video_frame_t out;
  std::memset(&out, 0, sizeof(out));
  const Dc1394Result result =
      check(dc1394_deinterlace_stereo_frames(in, &out, DC1394_STEREO_METHOD_INTERLACED),
            "dc1394_deinterlace_stereo_frames");
  if (result.ok()) {
    cv::Mat(static_cast<int>(out.size[1]), static_cast<int>(out.size[0]), CV_8UC1, out.image)
        .copyTo(*stacked);
  }
  std::free(out.image);
  return result;
}

// FRAME_INTERVAL_INQ's offset in a Format7 mode's registers (IIDC 1.31).
constexpr uint64_t kFrameIntervalInq = 0x050;

class Libdc1394Device : public Dc1394Device {
 public:
  explicit Libdc1394Device(dc1394camera_t* camera) : camera_(camera) {}
  ~Libdc1394Device() override {
    if (transmitting_) dc1394_video_set_transmission(camera_, DC1394_OFF);
    if (capturing_) dc1394_capture_stop(camera_);
    dc1394_camera_free(camera_);
  }

  uint64_t guid() const override { return camera_->guid; }
  uint32_t vendorId() const override { return camera_->vendor_id; }
  std::string model() const override {
    return std::string(camera_->vendor != nullptr ? camera_->vendor : "") + " " +
           (camera_->model != nullptr ? camera_->model : "");
  }

  Dc1394Result setIsoSpeed(int mbps) override {
    if (mbps == 800) {
      const auto result =
          check(dc1394_video_set_operation_mode(camera_, DC1394_OPERATION_MODE_1394B),
                "dc1394_video_set_operation_mode");
      if (!result.ok()) return result;
      return check(dc1394_video_set_iso_speed(camera_, DC1394_ISO_SPEED_800),
                   "dc1394_video_set_iso_speed");
    }
    const auto result =
        check(dc1394_video_set_operation_mode(camera_, DC1394_OPERATION_MODE_LEGACY),
              "dc1394_video_set_operation_mode");
    if (!result.ok()) return result;
    const dc1394speed_t speed = mbps == 100   ? DC1394_ISO_SPEED_100
                                : mbps == 200 ? DC1394_ISO_SPEED_200
                                              : DC1394_ISO_SPEED_400;
    return check(dc1394_video_set_iso_speed(camera_, speed), "dc1394_video_set_iso_speed");
  }

  Dc1394Result setVideoMode(const std::string& name) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    return check(dc1394_video_set_mode(camera_, mode), "dc1394_video_set_mode");
  }

  Dc1394Result setFrameRate(const std::string& name, double hz) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    if (dc1394_is_video_mode_scalable(mode) == DC1394_TRUE) {
      return Dc1394Result::failure("dc1394_video_set_framerate",
                                   "Format7 has no rate register (FRAME_RATE sets it)");
    }
    static const std::pair<double, dc1394framerate_t> rates[] = {
        {1.875, DC1394_FRAMERATE_1_875}, {3.75, DC1394_FRAMERATE_3_75}, {7.5, DC1394_FRAMERATE_7_5},
        {15.0, DC1394_FRAMERATE_15},     {30.0, DC1394_FRAMERATE_30},   {60.0, DC1394_FRAMERATE_60},
        {120.0, DC1394_FRAMERATE_120},   {240.0, DC1394_FRAMERATE_240}};
    for (const auto& rate : rates) {
      if (std::abs(rate.first - hz) < 1e-6) {
        return check(dc1394_video_set_framerate(camera_, rate.second),
                     "dc1394_video_set_framerate");
      }
    }
    return Dc1394Result::failure("dc1394_video_set_framerate",
                                 "no IIDC frame rate of " + std::to_string(hz) + " Hz");
  }

  Dc1394Result setFormat7(const std::string& name, const Dc1394Roi& roi,
                          const std::string& color_coding) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    uint32_t max_width = 0, max_height = 0;
    const auto size =
        check(dc1394_format7_get_max_image_size(camera_, mode, &max_width, &max_height),
              "dc1394_format7_get_max_image_size");
    if (!size.ok()) return size;
    const int width = roi.width > 0 ? roi.width : static_cast<int>(max_width) - roi.left;
    const int height = roi.height > 0 ? roi.height : static_cast<int>(max_height) - roi.top;
    const dc1394color_coding_t coding = color_coding == "mono16"  ? DC1394_COLOR_CODING_MONO16
                                        : color_coding == "raw16" ? DC1394_COLOR_CODING_RAW16
                                        : color_coding == "raw8"  ? DC1394_COLOR_CODING_RAW8
                                                                  : DC1394_COLOR_CODING_MONO8;
    return check(dc1394_format7_set_roi(camera_, mode, coding, DC1394_USE_RECOMMENDED, roi.left,
                                        roi.top, width, height),
                 "dc1394_format7_set_roi");
  }

  Dc1394Result format7PacketParameters(const std::string& name,
                                       Dc1394PacketParameters* parameters) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    uint32_t unit = 0, max = 0, recommended = 0, width = 0, height = 0, bits = 0;
    dc1394color_coding_t coding;
    auto result = check(dc1394_format7_get_packet_parameters(camera_, mode, &unit, &max),
                        "dc1394_format7_get_packet_parameters");
    if (result.ok()) {
      result = check(dc1394_format7_get_image_size(camera_, mode, &width, &height),
                     "dc1394_format7_get_image_size");
    }
    if (result.ok()) {
      result = check(dc1394_format7_get_color_coding(camera_, mode, &coding),
                     "dc1394_format7_get_color_coding");
    }
    if (result.ok()) {
      result = check(dc1394_get_color_coding_bit_size(coding, &bits),
                     "dc1394_get_color_coding_bit_size");
    }
    if (!result.ok()) return result;
    // "Ignore if zero" (format7.h): the camera has no recommendation then.
    if (dc1394_format7_get_recommended_packet_size(camera_, mode, &recommended) != DC1394_SUCCESS) {
      recommended = 0;
    }
    parameters->unit_bytes = static_cast<int>(unit);
    parameters->max_bytes = static_cast<int>(max);
    parameters->recommended_bytes = static_cast<int>(recommended);
    parameters->frame_bytes = static_cast<long>(width) * height * bits / 8;
    return result;
  }

  Dc1394Result setFormat7PacketSize(const std::string& name, int bytes) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    return check(dc1394_format7_set_packet_size(camera_, mode, static_cast<uint32_t>(bytes)),
                 "dc1394_format7_set_packet_size");
  }

  Dc1394Result frameRate(const std::string& name, double* hz) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    if (dc1394_is_video_mode_scalable(mode) != DC1394_TRUE) {
      dc1394framerate_t rate;
      auto result = check(dc1394_video_get_framerate(camera_, &rate), "dc1394_video_get_framerate");
      float value = 0.0f;
      if (result.ok()) {
        result = check(dc1394_framerate_as_float(rate, &value), "dc1394_framerate_as_float");
      }
      *hz = value;
      return result;
    }
    // FRAME_RATE in absolute control where the camera has it ...
    dc1394feature_info_t info;
    std::memset(&info, 0, sizeof(info));
    info.id = DC1394_FEATURE_FRAME_RATE;
    dc1394switch_t absolute = DC1394_OFF;
    float value = 0.0f;
    if (dc1394_feature_get(camera_, &info) == DC1394_SUCCESS && info.available == DC1394_TRUE &&
        dc1394_feature_get_absolute_control(camera_, DC1394_FEATURE_FRAME_RATE, &absolute) ==
            DC1394_SUCCESS &&
        absolute == DC1394_ON &&
        dc1394_feature_get_absolute_value(camera_, DC1394_FEATURE_FRAME_RATE, &value) ==
            DC1394_SUCCESS &&
        value > 0.0f) {
      *hz = value;
      return Dc1394Result::success();
    }
    // ... else the mode's FRAME_INTERVAL_INQ (IIDC 1.31: an IEEE float in
    // seconds; dc1394_format7_get_frame_interval converts the register's
    // integer value instead of its bits, so it is read here) ...
    uint32_t bits = 0;
    if (dc1394_get_format7_register(camera_, mode, kFrameIntervalInq, &bits) == DC1394_SUCCESS &&
        bits != 0) {
      float interval = 0.0f;
      std::memcpy(&interval, &bits, sizeof(interval));
      if (interval > 1e-4f && interval < 100.0f) {
        *hz = 1.0 / interval;
        return Dc1394Result::success();
      }
    }
    // ... else one packet per isochronous cycle (8000 per second).
    uint32_t packets = 0;
    auto result = check(dc1394_format7_get_packets_per_frame(camera_, mode, &packets),
                        "dc1394_format7_get_packets_per_frame");
    if (result.ok() && packets == 0) {
      result = Dc1394Result::failure("dc1394_format7_get_packets_per_frame", "0 packets per frame");
    }
    if (result.ok()) *hz = 8000.0 / static_cast<double>(packets);
    return result;
  }

  Dc1394Result format7ColorFilter(const std::string& name, std::string* pattern) override {
    dc1394video_mode_t mode;
    const auto known = videoModeOf(name, &mode);
    if (!known.ok()) return known;
    dc1394color_filter_t filter;
    const auto result = check(dc1394_format7_get_color_filter(camera_, mode, &filter),
                              "dc1394_format7_get_color_filter");
    pattern->clear();
    if (!result.ok()) return result;
    switch (filter) {
      case DC1394_COLOR_FILTER_RGGB:
        *pattern = "rggb";
        break;
      case DC1394_COLOR_FILTER_GBRG:
        *pattern = "gbrg";
        break;
      case DC1394_COLOR_FILTER_GRBG:
        *pattern = "grbg";
        break;
      case DC1394_COLOR_FILTER_BGGR:
        *pattern = "bggr";
        break;
    }
    return result;
  }

  Dc1394Result featureInfo(Dc1394Feature feature, Dc1394FeatureInfo* info) override {
    dc1394feature_info_t raw;
    std::memset(&raw, 0, sizeof(raw));
    raw.id = toDc1394(feature);
    const auto result = check(dc1394_feature_get(camera_, &raw), "dc1394_feature_get");
    if (!result.ok()) return result;
    *info = Dc1394FeatureInfo();
    info->available = raw.available == DC1394_TRUE;
    info->on_off_capable = raw.on_off_capable == DC1394_TRUE;
    for (uint32_t i = 0; i < raw.modes.num; ++i) {
      info->manual_capable |= raw.modes.modes[i] == DC1394_FEATURE_MODE_MANUAL;
      info->auto_capable |= raw.modes.modes[i] == DC1394_FEATURE_MODE_AUTO;
    }
    info->raw_min = raw.min;
    info->raw_max = raw.max;
    info->absolute_capable = raw.absolute_capable == DC1394_TRUE;
    if (info->available && info->absolute_capable) {
      float min = 0.0f, max = 0.0f;
      const auto bounds = check(dc1394_feature_get_absolute_boundaries(camera_, raw.id, &min, &max),
                                "dc1394_feature_get_absolute_boundaries");
      if (!bounds.ok()) return bounds;
      info->absolute_min = min;
      info->absolute_max = max;
    }
    return result;
  }

  Dc1394Result setFeatureMode(Dc1394Feature feature, bool manual) override {
    const dc1394feature_t id = toDc1394(feature);
    dc1394bool_t switchable = DC1394_FALSE;
    if (dc1394_feature_is_switchable(camera_, id, &switchable) == DC1394_SUCCESS &&
        switchable == DC1394_TRUE) {
      const auto power =
          check(dc1394_feature_set_power(camera_, id, DC1394_ON), "dc1394_feature_set_power");
      if (!power.ok()) return power;
    }
    return check(dc1394_feature_set_mode(
                     camera_, id, manual ? DC1394_FEATURE_MODE_MANUAL : DC1394_FEATURE_MODE_AUTO),
                 "dc1394_feature_set_mode");
  }

  Dc1394Result setAbsoluteControl(Dc1394Feature feature, bool on) override {
    return check(dc1394_feature_set_absolute_control(camera_, toDc1394(feature),
                                                     on ? DC1394_ON : DC1394_OFF),
                 "dc1394_feature_set_absolute_control");
  }

  Dc1394Result setAbsoluteValue(Dc1394Feature feature, double value) override {
    return check(
        dc1394_feature_set_absolute_value(camera_, toDc1394(feature), static_cast<float>(value)),
        "dc1394_feature_set_absolute_value");
  }

  Dc1394Result setRawValue(Dc1394Feature feature, uint32_t value) override {
    return check(dc1394_feature_set_value(camera_, toDc1394(feature), value),
                 "dc1394_feature_set_value");
  }

  Dc1394Result setFeaturePower(Dc1394Feature feature, bool on) override {
    return check(dc1394_feature_set_power(camera_, toDc1394(feature), on ? DC1394_ON : DC1394_OFF),
                 "dc1394_feature_set_power");
  }

  Dc1394Result absoluteValue(Dc1394Feature feature, double* value) override {
    float held = 0.0f;
    const auto result = check(dc1394_feature_get_absolute_value(camera_, toDc1394(feature), &held),
                              "dc1394_feature_get_absolute_value");
    *value = held;
    return result;
  }

  Dc1394Result rawValue(Dc1394Feature feature, uint32_t* value) override {
    return check(dc1394_feature_get_value(camera_, toDc1394(feature), value),
                 "dc1394_feature_get_value");
  }

  Dc1394Result setTrigger(const Dc1394Trigger& trigger) override {
    if (trigger.on) {
      auto result = check(dc1394_external_trigger_set_mode(camera_, DC1394_TRIGGER_MODE_0),
                          "dc1394_external_trigger_set_mode");
      if (result.ok() && trigger.select_source) {
        result = check(dc1394_external_trigger_set_source(
                           camera_, static_cast<dc1394trigger_source_t>(DC1394_TRIGGER_SOURCE_0 +
                                                                        trigger.source)),
                       "dc1394_external_trigger_set_source");
      }
      if (result.ok()) {
        result = check(
            dc1394_external_trigger_set_polarity(
                camera_, trigger.rising ? DC1394_TRIGGER_ACTIVE_HIGH : DC1394_TRIGGER_ACTIVE_LOW),
            "dc1394_external_trigger_set_polarity");
      }
      if (!result.ok()) return result;
    }
    return check(dc1394_external_trigger_set_power(camera_, trigger.on ? DC1394_ON : DC1394_OFF),
                 "dc1394_external_trigger_set_power");
  }

  Dc1394Result triggerSources(std::vector<int>* sources) override {
    sources->clear();
    dc1394trigger_sources_t supported;
    std::memset(&supported, 0, sizeof(supported));
    const auto result = check(dc1394_external_trigger_get_supported_sources(camera_, &supported),
                              "dc1394_external_trigger_get_supported_sources");
    if (!result.ok()) return result;
    for (uint32_t i = 0; i < supported.num && i < DC1394_TRIGGER_SOURCE_NUM; ++i) {
      const int input = static_cast<int>(supported.sources[i]) - DC1394_TRIGGER_SOURCE_0;
      if (input >= 0 && input <= 3) sources->push_back(input);
    }
    return result;
  }

  Dc1394Result loadMemoryChannel(uint32_t channel) override {
    return check(dc1394_memory_load(camera_, channel), "dc1394_memory_load");
  }

  Dc1394Result readRegister(uint64_t offset, uint32_t* value) override {
    return check(dc1394_get_control_register(camera_, offset, value),
                 "dc1394_get_control_register");
  }

  Dc1394Result writeRegister(uint64_t offset, uint32_t value) override {
    return check(dc1394_set_control_register(camera_, offset, value),
                 "dc1394_set_control_register");
  }

  Dc1394Result setupCapture(int dma_buffers) override {
    if (capturing_) {
      dc1394_capture_stop(camera_);
      capturing_ = false;
    }
    const auto result = check(dc1394_capture_setup(camera_, static_cast<uint32_t>(dma_buffers),
                                                   DC1394_CAPTURE_FLAGS_DEFAULT),
                              "dc1394_capture_setup");
    capturing_ = result.ok();
    return result;
  }

  Dc1394Result setTransmission(bool on) override {
    const auto result = check(dc1394_video_set_transmission(camera_, on ? DC1394_ON : DC1394_OFF),
                              "dc1394_video_set_transmission");
    if (result.ok()) transmitting_ = on;
    return result;
  }

  Dc1394Result dequeue(double timeout_s, Dc1394Image* image, bool* got) override {
    *got = false;
    if (!capturing_) return Dc1394Result::failure("dc1394_capture_dequeue", "capture not set up");
    dc1394video_frame_t* frame = nullptr;
    auto result = check(dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_POLL, &frame),
                        "dc1394_capture_dequeue");
    if (result.ok() && frame == nullptr && timeout_s > 0.0) {
      // Wait on the capture file descriptor, never longer than the timeout:
      // POLICY_WAIT polls without one and hangs when the camera stops.
      pollfd descriptor;
      descriptor.fd = dc1394_capture_get_fileno(camera_);
      descriptor.events = POLLIN;
      descriptor.revents = 0;
      const int ready = ::poll(&descriptor, 1, static_cast<int>(std::ceil(timeout_s * 1e3)));
      if (ready < 0 && errno != EINTR) {
        return Dc1394Result::failure("poll", std::strerror(errno));
      }
      if (ready <= 0) return Dc1394Result::success();  // timed out, or a signal (Ctrl-C)
      result = check(dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_POLL, &frame),
                     "dc1394_capture_dequeue");
    }
    if (!result.ok() || frame == nullptr) return result;
    if (dc1394_capture_is_frame_corrupt(camera_, frame) == DC1394_TRUE) {
      dc1394_capture_enqueue(camera_, frame);
      return Dc1394Result::failure("dc1394_capture_is_frame_corrupt",
                                   "frame corrupt (packets lost)");
    }
    libdc1394FrameToImage(*frame, image);
    *got = true;
    return check(dc1394_capture_enqueue(camera_, frame), "dc1394_capture_enqueue");
  }

 private:
  dc1394camera_t* camera_;
  bool capturing_ = false;
  bool transmitting_ = false;
};

class Libdc1394Bus : public Dc1394Bus {
 public:
  ~Libdc1394Bus() override { close(); }

  Dc1394Result open() override {
    if (context_ != nullptr) return Dc1394Result::success();
    context_ = dc1394_new();
    if (context_ == nullptr) {
      return Dc1394Result::failure("dc1394_new",
                                   "libdc1394 found no FireWire platform (is firewire-ohci "
                                   "loaded and /dev/fw* readable?)");
    }
    return Dc1394Result::success();
  }

  void close() override {
    if (context_ != nullptr) dc1394_free(context_);
    context_ = nullptr;
  }

  std::string name() const override {
    glob_t found;
    std::string nodes;
    if (::glob("/dev/fw*", 0, nullptr, &found) == 0) {
      for (size_t i = 0; i < found.gl_pathc; ++i) {
        nodes += (nodes.empty() ? "" : ", ") + std::string(found.gl_pathv[i]);
      }
    }
    ::globfree(&found);
    return "FireWire bus (" + (nodes.empty() ? std::string("no /dev/fw* device") : nodes) + ")";
  }

  Dc1394Result enumerate(std::vector<uint64_t>* guids) override {
    guids->clear();
    if (context_ == nullptr)
      return Dc1394Result::failure("dc1394_camera_enumerate", "bus not open");
    dc1394camera_list_t* list = nullptr;
    const auto result = check(dc1394_camera_enumerate(context_, &list), "dc1394_camera_enumerate");
    if (result.ok() && list != nullptr) {
      for (uint32_t i = 0; i < list->num; ++i) guids->push_back(list->ids[i].guid);
    }
    if (list != nullptr) dc1394_camera_free_list(list);
    return result;
  }

  Dc1394Result openCamera(uint64_t guid, std::unique_ptr<Dc1394Device>* device) override {
    if (context_ == nullptr) return Dc1394Result::failure("dc1394_camera_new", "bus not open");
    dc1394camera_t* camera = dc1394_camera_new(context_, guid);
    if (camera == nullptr) {
      return Dc1394Result::failure("dc1394_camera_new",
                                   "the camera could not be initialised (in use by another "
                                   "process, or no write access to its /dev/fw* node?)");
    }
    *device = std::make_unique<Libdc1394Device>(camera);
    return Dc1394Result::success();
  }

 private:
  dc1394_t* context_ = nullptr;
};

}  // namespace

std::unique_ptr<Dc1394Bus> makeLibdc1394Bus() {
  return std::make_unique<Libdc1394Bus>();
}

Dc1394Result deinterlaceDc1394Stereo(const cv::Mat& interleaved, cv::Mat* stacked) {
  if (interleaved.type() != CV_8UC2 || interleaved.empty()) {
    return Dc1394Result::failure("dc1394_deinterlace_stereo_frames",
                                 "expects a non-empty CV_8UC2 frame");
  }
  cv::Mat bytes = interleaved.isContinuous() ? interleaved : interleaved.clone();
  dc1394video_frame_t in;
  std::memset(&in, 0, sizeof(in));
  in.image = bytes.data;
  in.size[0] = static_cast<uint32_t>(bytes.cols);
  in.size[1] = static_cast<uint32_t>(bytes.rows);
  in.color_coding = DC1394_COLOR_CODING_MONO16;
  in.data_depth = 16;
  in.stride = static_cast<uint32_t>(bytes.step);
  in.image_bytes = static_cast<uint32_t>(bytes.total() * bytes.elemSize());
  in.total_bytes = in.image_bytes;
  in.allocated_image_bytes = in.image_bytes;
  return deinterlace(&in, stacked);
}

void libdc1394FrameToImage(const dc1394video_frame_t& frame, Dc1394Image* image) {
  image->stamp_s = static_cast<double>(frame.timestamp) * 1e-6;
  image->coding = codingName(frame.color_coding);
  image->data_depth = static_cast<int>(frame.data_depth);
  image->frames_behind = static_cast<int>(frame.frames_behind);
  const bool two_bytes = frame.color_coding == DC1394_COLOR_CODING_MONO16 ||
                         frame.color_coding == DC1394_COLOR_CODING_RAW16 ||
                         frame.color_coding == DC1394_COLOR_CODING_YUV422;
  const bool one_byte = frame.color_coding == DC1394_COLOR_CODING_MONO8 ||
                        frame.color_coding == DC1394_COLOR_CODING_RAW8;
  if (two_bytes || one_byte) {
    wrapFrame(frame, two_bytes ? 2 : 1).copyTo(image->bytes);  // the ring's buffer goes back
  } else {
    image->bytes.release();
  }
}

bool libdc1394KnowsVideoMode(const std::string& mode) {
  return videoModes().count(mode) > 0;
}

}  // namespace hdr_stereo::camera
