#pragma once

// A fake IIDC bus for the dc1394 backend's tests (the gtest and the node's
// rostest): cameras that behave as real ones do where the backend must cope.
// - Frames come at the camera's own period and phase (two free-running
//   cameras are out of phase), into a DMA ring of dma_buffers frames that
//   keeps the oldest and loses new ones when full (a backlog); a dequeue waits
//   for the next frame, but never longer than its timeout, on the fake clock.
// - State persists across opens, as a camera's registers do: transmission,
//   external trigger, feature modes and values, vendor registers.
// - libdc1394's swallowed errors: a call can "succeed" and change nothing
//   (dc1394_feature_set_absolute_value in 2.2.6); absolute values are rounded
//   to the camera's register step.
// - Exposure takes effect on a later frame, with its own delay for SHUTTER and
//   GAIN; the exposure each frame was really taken with is recorded.
// - An external trigger: frames come on a shared pulse train's edges only,
//   its source selectable only where the camera lists sources.
// - Isochronous bandwidth booked per camera at capture setup as libdc1394
//   books it (bytes per packet / 4 + 3, times 1600 Mb/s / speed) against the
//   bus's 4915 units a cycle; Format7 cameras run at the rate their packet
//   size carries, FRAME_RATE's where it is powered on, at most their sensor's.
// - Feature writes that take time per camera; a vendor ID (Point Grey's
//   registers only on Point Grey cameras); corrupt frames whose bytes are
//   shifted by lost packets (juju cannot tell); an embedded frame counter.

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_camera_state.h"
#include "hdr_stereo/camera/dc1394_exposure.h"

namespace hdr_stereo::camera {
namespace fake {

// The time the cameras live in: the test's injected clock, or the wall clock.
struct FakeClock {
  std::function<double()> now;
  std::function<void(double)> sleep;  // lets this much time pass [s]
};

// A pulse generator wired to the cameras' trigger inputs.
struct FakeTriggerPulses {
  int source = 0;  // the trigger input it is wired to
  double period_s = 0.04;
  double phase_s = 0.0;  // edges at phase + j * period
};

struct FakeFrame {
  long number = 0;  // k: taken at phase + k * period (or the trigger edge j)
  double time_s = 0.0;
  Exposure exposure;     // what it was taken with
  bool shifted = false;  // packets were lost: its bytes arrive shifted
};

// The isochronous resources of one bus.
struct FakeIsoBus {
  int units_free = 4915;
};

// One camera on the fake bus; it outlives the device objects that open it.
struct FakeCamera {
  uint64_t guid = 0;
  FakeClock* clock = nullptr;
  std::map<Dc1394Feature, Dc1394FeatureInfo> features;
  bool has_trigger = true;
  std::vector<int> trigger_sources{0, 1, 2, 3};  // empty: no source selection
  uint32_t vendor_id = kDc1394PointGreyVendorId;

  // Format7 and the bus.
  bool format7 = false;
  int iso_speed = 400;
  int packet_unit_bytes = 8;
  int packet_max_bytes_s400 = 4096;  // doubles at 800 Mb/s
  int packet_bytes = 0;              // 0: the recommended one, the largest
  double sensor_max_rate_hz = 0.0;   // > 0: the sensor cannot go faster
  FakeIsoBus* iso_bus = nullptr;
  int booked_units = 0;

  // State that persists across opens.
  std::map<Dc1394Feature, bool> manual;
  std::map<Dc1394Feature, bool> power;
  std::map<Dc1394Feature, bool> absolute_control;
  std::map<Dc1394Feature, double> absolute_value;
  std::map<Dc1394Feature, double> absolute_step;  // the camera rounds to this
  std::map<Dc1394Feature, uint32_t> raw_value;
  std::map<uint64_t, uint32_t> registers;  // vendor registers the camera has
  std::set<uint64_t> read_only_registers;
  bool transmitting = false;
  Dc1394Trigger trigger;
  int memory_channel_loads = 0;

  // Faults.
  std::vector<std::string> calls;
  std::string failing_call;               // this libdc1394 call fails
  std::set<std::string> swallowed_calls;  // these report success and do nothing
  int capture_failures = 0;               // the next this many dequeues fail
  int frames_to_lose = 0;                 // the next this many frames are lost (a corrupt packet)
  bool stalled = false;                   // sends nothing, transmission or not
  std::optional<double> transmission_off_at_s;  // another program switches it off then
  double open_time_s = 0.05;                    // dc1394_camera_new reads the config ROM
  double transmission_time_s = 0.0;             // switching transmission on waits for it to start
  double write_time_s = 0.0;                    // each feature write takes this long
  int frames_to_shift = 0;                      // the next this many frames arrive shifted
  int shift_bytes = 40;                         // by this much (a lost packet)

  // Pictures.
  uint8_t pixel = 0;  // grey level; interleaved: the high byte's eye, the low one is pixel + 1
  double level_per_exposure = 0.0;  // > 0: grey level = this x shutter [s] x gain (linear), clipped
  int width = 64;
  int height = 48;
  std::string coding = "mono8";  // as frames arrive: mono8, mono16, raw16, ...
  int data_depth = 8;
  std::optional<uint16_t> value16;  // 16-bit codings: every pixel's value (else pixel * 256 + 255)
  bool interleaved = false;
  std::string bayer;          // a colour sensor's filter: frames are its mosaic of `colour`
  cv::Vec3b colour{0, 0, 0};  // r, g, b

  // Timing.
  double phase_s = 0.0;          // free running: frames at phase + k * period
  double asked_rate_hz = 30.0;   // set by the backend
  double fixed_rate_hz = 0.0;    // > 0: runs at this whatever is asked (Format7 packet size)
  int shutter_delay_frames = 1;  // a write shows from the frame this many after the one it followed
  int gain_delay_frames = 1;
  FakeTriggerPulses* pulses = nullptr;

  // What happened.
  bool open = false;
  int times_opened = 0;
  bool capturing = false;
  int dma_buffers = 0;
  std::deque<FakeFrame> ring;
  std::vector<FakeFrame> delivered;  // dequeued, in order
  int lost = 0;                      // came while the ring was full

  double periodS() const { return 1.0 / rateHz(); }
  double rateHz() const {
    if (fixed_rate_hz > 0.0) return fixed_rate_hz;
    if (!format7) return asked_rate_hz;
    // One packet a cycle: the packet size sets how fast a frame goes ...
    const long packets = (frameBytes() + packetBytes() - 1) / packetBytes();
    double rate = 8000.0 / static_cast<double>(packets);
    // ... FRAME_RATE slows it where powered on, manual and absolute ...
    auto on = [&](const auto& map) {
      const auto found = map.find(Dc1394Feature::kFrameRate);
      return found != map.end() && found->second;
    };
    if (features.count(Dc1394Feature::kFrameRate) > 0 && on(power) && on(manual) &&
        on(absolute_control)) {
      rate = std::min(rate, absolute_value.at(Dc1394Feature::kFrameRate));
    }
    // ... and the sensor has its own limit.
    return sensor_max_rate_hz > 0.0 ? std::min(rate, sensor_max_rate_hz) : rate;
  }
  long frameBytes() const {
    const bool two = interleaved || coding == "mono16" || coding == "raw16";
    return static_cast<long>(width) * height * (two ? 2 : 1);
  }
  int maxPacketBytes() const { return packet_max_bytes_s400 * iso_speed / 400; }
  int packetBytes() const { return packet_bytes > 0 ? packet_bytes : maxPacketBytes(); }
  // libdc1394's booking, written out again here (not the backend's function).
  int bandwidthUnits() const {
    const long bytes = format7
                           ? packetBytes()
                           : static_cast<long>(std::ceil(frameBytes() * asked_rate_hz / 8000.0));
    const int shift = iso_speed == 100 ? 4 : iso_speed == 200 ? 3 : iso_speed == 800 ? 1 : 2;
    return static_cast<int>((bytes + 3) / 4 + 3) << shift;
  }
  double now() const { return clock != nullptr ? clock->now() : 0.0; }

  Dc1394Result call(const std::string& name, const std::string& what) {
    calls.push_back(what);
    if (name == failing_call) return Dc1394Result::failure(name, "Generic failure");
    return Dc1394Result::success();
  }
  bool swallowed(const std::string& name) const { return swallowed_calls.count(name) > 0; }

  // Feature writes with their time, for the exposure each frame was taken with.
  void recordWrite(Dc1394Feature feature, double value) {
    if (writes[feature].empty()) initial[feature] = value_in_units(feature);
    writes[feature].push_back({now(), value});
  }
  double value_in_units(Dc1394Feature feature) const {
    const auto a = absolute_value.find(feature);
    if (a != absolute_value.end()) return a->second;
    const auto r = raw_value.find(feature);
    return r != raw_value.end() ? r->second : 0.0;
  }
  // The value a feature has for a frame at t, d frames after the write's frame.
  double valueFor(Dc1394Feature feature, double t, int delay) const {
    const double before = t - (delay - 1) * framePeriod();  // in frames, triggered or not
    const auto found = writes.find(feature);
    if (found == writes.end() || found->second.empty()) return value_in_units(feature);
    double value = initial.at(feature);
    for (const auto& write : found->second) {
      if (write.time_s < before - 1e-9) value = write.value;
    }
    return value;
  }

  // Frames while capturing and sending: free running, or on trigger edges.
  bool sending() const {
    if (!capturing || !transmitting || stalled) return false;
    if (!trigger.on) return true;
    return pulses != nullptr && pulses->source == trigger.source;
  }
  double framePeriod() const { return trigger.on ? pulses->period_s : periodS(); }
  double framePhase() const { return trigger.on ? pulses->phase_s : phase_s; }
  double frameTime(long k) const { return framePhase() + k * framePeriod(); }

  // Brings the ring up to now. Called before and after every change of what
  // the camera does, so that frames start from the moment it starts sending.
  void produce() {
    const double t = now();
    if (transmission_off_at_s && t >= *transmission_off_at_s) {
      produceUntil(*transmission_off_at_s);
      transmitting = false;
      transmission_off_at_s.reset();
    }
    produceUntil(t);
  }
  void produceUntil(double t) {
    if (!sending()) {
      next_k.reset();
      return;
    }
    if (!next_k) next_k = static_cast<long>(std::floor((t - framePhase()) / framePeriod())) + 1;
    while (frameTime(*next_k) <= t + 1e-12) {
      FakeFrame frame;
      frame.number = *next_k;
      frame.time_s = frameTime(*next_k);
      frame.exposure.shutter_s =
          valueFor(Dc1394Feature::kShutter, frame.time_s, shutter_delay_frames);
      frame.exposure.gain_db = valueFor(Dc1394Feature::kGain, frame.time_s, gain_delay_frames);
      if (frames_to_shift > 0) {
        --frames_to_shift;
        frame.shifted = true;
      }
      if (frames_to_lose > 0) {
        --frames_to_lose;
        ++lost;
      } else if (static_cast<int>(ring.size()) < dma_buffers) {
        ring.push_back(frame);
      } else {
        ++lost;
      }
      ++*next_k;
    }
  }
  double nextFrameTime() const {
    if (!sending()) return std::numeric_limits<double>::infinity();
    if (next_k) return frameTime(*next_k);
    return frameTime(static_cast<long>(std::floor((now() - framePhase()) / framePeriod())) + 1);
  }

  // The register value of a setting: the value itself under raw control; under
  // absolute control a map of the camera's own (logarithmic for the shutter,
  // as many cameras have), which the backend cannot know.
  uint32_t rawFor(Dc1394Feature feature, double value) const {
    const auto info = features.find(feature);
    if (info == features.end() || !info->second.absolute_capable) {
      return static_cast<uint32_t>(std::lround(value));
    }
    const auto& f = info->second;
    const double span = static_cast<double>(f.raw_max) - f.raw_min;
    const double fraction =
        feature == Dc1394Feature::kShutter
            ? std::log(value / f.absolute_min) / std::log(f.absolute_max / f.absolute_min)
            : (value - f.absolute_min) / (f.absolute_max - f.absolute_min);
    return static_cast<uint32_t>(std::lround(f.raw_min + std::clamp(fraction, 0.0, 1.0) * span));
  }

  bool littleEndian() const {
    const auto found = registers.find(kDc1394ImageDataFormatRegister);
    return found != registers.end() && (found->second & 1u) == 0;
  }

  cv::Mat bytes(const FakeFrame& frame) const {
    cv::Mat out = pixels(frame);
    // Point Grey's embedded image information: big-endian quadlets in the
    // first bytes, in FRAME_INFO's order (timestamp, gain, shutter).
    const auto info = registers.find(kDc1394FrameInfoRegister);
    if (info != registers.end()) {
      std::vector<uint32_t> quadlets;
      if (info->second & kDc1394EmbedTimestamp) quadlets.push_back(0x12345678u);
      if (info->second & kDc1394EmbedGain) {
        quadlets.push_back(0x82000000u | rawFor(Dc1394Feature::kGain, frame.exposure.gain_db));
      }
      if (info->second & kDc1394EmbedShutter) {
        quadlets.push_back(0x82000000u | rawFor(Dc1394Feature::kShutter, frame.exposure.shutter_s));
      }
      if (info->second & kDc1394EmbedFrameCounter) {
        quadlets.push_back(static_cast<uint32_t>(frame.number));
      }
      uint8_t* row = out.ptr<uint8_t>(0);
      for (size_t q = 0; q < quadlets.size(); ++q) {
        for (int b = 0; b < 4; ++b) row[4 * q + b] = (quadlets[q] >> (24 - 8 * b)) & 0xff;
      }
    }
    if (frame.shifted) {
      // A packet lost: the frame's bytes slide by its size, the previous
      // frame's tail (here: the same level) in front.
      cv::Mat flat = out.reshape(1, 1).clone();
      const int n = static_cast<int>(flat.total());
      uint8_t* bytes = flat.ptr<uint8_t>(0);
      std::memmove(bytes + shift_bytes, bytes, static_cast<size_t>(n - shift_bytes));
      std::fill(bytes, bytes + shift_bytes, bytes[shift_bytes + 4 * 8]);
      out = flat.reshape(out.channels(), out.rows);
    }
    return out;
  }

  cv::Mat pixels(const FakeFrame& frame) const {
    if (interleaved) {
      cv::Mat out(height, width, CV_8UC2);
      const uint8_t high = pixel, low = static_cast<uint8_t>(pixel + 1);
      out.setTo(littleEndian() ? cv::Scalar(low, high) : cv::Scalar(high, low));
      return out;
    }
    if (coding == "mono16" || coding == "raw16") {
      const uint16_t value = value16.value_or(static_cast<uint16_t>(pixel * 256 + 255));
      const uint8_t high = static_cast<uint8_t>(value >> 8), low = value & 0xff;
      cv::Mat out(height, width, CV_8UC2);
      out.setTo(littleEndian() ? cv::Scalar(low, high) : cv::Scalar(high, low));
      return out;
    }
    double level = pixel;
    if (level_per_exposure > 0.0) {
      level = std::min(255.0, std::round(level_per_exposure * frame.exposure.shutter_s *
                                         std::pow(10.0, frame.exposure.gain_db / 20.0)));
    }
    cv::Mat out(height, width, CV_8UC1, cv::Scalar(level));
    if (!bayer.empty()) {
      // The filter's 2x2 tile: which of r, g, b each position sees.
      auto channel = [&](char c) { return c == 'r' ? 0 : c == 'g' ? 1 : 2; };
      for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
          out.at<uint8_t>(r, c) = colour[channel(bayer[2 * (r % 2) + (c % 2)])];
        }
      }
    }
    return out;
  }

 private:
  struct Write {
    double time_s;
    double value;
  };
  std::map<Dc1394Feature, std::vector<Write>> writes;
  std::map<Dc1394Feature, double> initial;
  std::optional<long> next_k;
};

inline Dc1394FeatureInfo absoluteFeature(uint32_t raw_min, uint32_t raw_max, double min,
                                         double max) {
  Dc1394FeatureInfo info;
  info.available = info.manual_capable = info.auto_capable = info.absolute_capable = true;
  info.raw_min = raw_min;
  info.raw_max = raw_max;
  info.absolute_min = min;
  info.absolute_max = max;
  return info;
}

inline Dc1394FeatureInfo rawFeature(uint32_t raw_min, uint32_t raw_max) {
  Dc1394FeatureInfo info;
  info.available = info.manual_capable = info.auto_capable = true;
  info.raw_min = raw_min;
  info.raw_max = raw_max;
  return info;
}

inline std::shared_ptr<FakeCamera> absoluteCamera(uint64_t guid, uint8_t pixel) {
  auto camera = std::make_shared<FakeCamera>();
  camera->guid = guid;
  camera->pixel = pixel;
  camera->features[Dc1394Feature::kShutter] = absoluteFeature(1, 4095, 20e-6, 0.066);
  camera->features[Dc1394Feature::kGain] = absoluteFeature(0, 680, 0.0, 24.0);
  camera->absolute_value[Dc1394Feature::kShutter] = 0.01;
  camera->absolute_value[Dc1394Feature::kGain] = 0.0;
  return camera;
}

inline std::shared_ptr<FakeCamera> rawCamera(uint64_t guid, uint8_t pixel) {
  auto camera = std::make_shared<FakeCamera>();
  camera->guid = guid;
  camera->pixel = pixel;
  camera->features[Dc1394Feature::kShutter] = rawFeature(1, 1001);
  camera->features[Dc1394Feature::kGain] = rawFeature(16, 64);
  camera->raw_value[Dc1394Feature::kShutter] = 100;
  camera->raw_value[Dc1394Feature::kGain] = 16;
  return camera;
}

class FakeDevice : public Dc1394Device {
 public:
  explicit FakeDevice(std::shared_ptr<FakeCamera> camera) : camera_(std::move(camera)) {
    camera_->open = true;
    ++camera_->times_opened;
  }
  ~FakeDevice() override {
    if (turned_on_) camera_->transmitting = false;
    release();
    camera_->capturing = false;
    camera_->ring.clear();
    camera_->open = false;
  }

  uint64_t guid() const override { return camera_->guid; }
  std::string model() const override { return "Fake IIDC"; }
  uint32_t vendorId() const override { return camera_->vendor_id; }
  Dc1394Result setIsoSpeed(int mbps) override {
    const auto result = camera_->call("dc1394_video_set_iso_speed", "iso " + std::to_string(mbps));
    if (result.ok()) camera_->iso_speed = mbps;
    return result;
  }
  Dc1394Result setVideoMode(const std::string& mode) override {
    const auto result = camera_->call("dc1394_video_set_mode", "mode " + mode);
    if (result.ok()) camera_->format7 = mode.rfind("format7_", 0) == 0;
    return result;
  }
  Dc1394Result setFrameRate(const std::string&, double hz) override {
    if (camera_->format7) {
      return Dc1394Result::failure("dc1394_video_set_framerate", "Format7 has no rate register");
    }
    const auto result = camera_->call("dc1394_video_set_framerate", "rate " + std::to_string(hz));
    if (result.ok()) camera_->asked_rate_hz = hz;
    return result;
  }
  Dc1394Result frameRate(const std::string&, double* hz) override {
    const auto result = camera_->call("dc1394_video_get_framerate", "get rate");
    camera_->calls.pop_back();
    *hz = 1.0 / camera_->periodS();
    return result;
  }
  Dc1394Result setFormat7(const std::string& mode, const Dc1394Roi& roi,
                          const std::string& coding) override {
    const auto result = camera_->call(
        "dc1394_format7_set_roi", "format7 " + mode + " " + std::to_string(roi.left) + "," +
                                      std::to_string(roi.top) + " " + std::to_string(roi.width) +
                                      "x" + std::to_string(roi.height) + " " + coding);
    if (result.ok()) {
      camera_->packet_bytes = 0;  // libdc1394's USE_RECOMMENDED
      if (roi.width > 0) camera_->width = roi.width;
      if (roi.height > 0) camera_->height = roi.height;
    }
    return result;
  }
  Dc1394Result format7PacketParameters(const std::string&,
                                       Dc1394PacketParameters* parameters) override {
    parameters->unit_bytes = camera_->packet_unit_bytes;
    parameters->max_bytes = camera_->maxPacketBytes();
    parameters->recommended_bytes = camera_->maxPacketBytes();
    parameters->frame_bytes = camera_->frameBytes();
    return Dc1394Result::success();
  }
  Dc1394Result setFormat7PacketSize(const std::string&, int bytes) override {
    if (bytes <= 0 || bytes % camera_->packet_unit_bytes != 0 ||
        bytes > camera_->maxPacketBytes()) {
      return Dc1394Result::failure("dc1394_format7_set_packet_size", "Invalid argument value");
    }
    const auto result =
        camera_->call("dc1394_format7_set_packet_size", "packet " + std::to_string(bytes));
    if (result.ok()) {
      camera_->produce();
      camera_->packet_bytes = bytes;
    }
    return result;
  }
  Dc1394Result format7ColorFilter(const std::string&, std::string* pattern) override {
    *pattern = camera_->coding.rfind("raw", 0) == 0 ? camera_->bayer : "";
    return Dc1394Result::success();
  }
  Dc1394Result featureInfo(Dc1394Feature feature, Dc1394FeatureInfo* info) override {
    const auto result = camera_->call("dc1394_feature_get", "");
    camera_->calls.pop_back();
    const auto found = camera_->features.find(feature);
    *info = found == camera_->features.end() ? Dc1394FeatureInfo() : found->second;
    return result;
  }
  Dc1394Result setFeatureMode(Dc1394Feature feature, bool manual) override {
    const auto result =
        camera_->call("dc1394_feature_set_mode",
                      std::string(dc1394FeatureName(feature)) + (manual ? " manual" : " auto"));
    if (result.ok()) camera_->manual[feature] = manual;
    return result;
  }
  Dc1394Result setFeaturePower(Dc1394Feature feature, bool on) override {
    const auto result =
        camera_->call("dc1394_feature_set_power",
                      std::string(dc1394FeatureName(feature)) + (on ? " on" : " off"));
    if (result.ok()) camera_->power[feature] = on;
    return result;
  }
  Dc1394Result setAbsoluteControl(Dc1394Feature feature, bool on) override {
    camera_->absolute_control[feature] = on;
    return camera_->call("dc1394_feature_set_absolute_control", "");
  }
  Dc1394Result setAbsoluteValue(Dc1394Feature feature, double value) override {
    camera_->produce();
    if (camera_->write_time_s > 0.0) camera_->clock->sleep(camera_->write_time_s);
    const auto result = camera_->call("dc1394_feature_set_absolute_value", "");
    if (!result.ok() || camera_->swallowed("dc1394_feature_set_absolute_value")) return result;
    const auto step = camera_->absolute_step.find(feature);
    if (step != camera_->absolute_step.end())
      value = std::round(value / step->second) * step->second;
    camera_->recordWrite(feature, value);
    camera_->absolute_value[feature] = value;
    return result;
  }
  Dc1394Result setRawValue(Dc1394Feature feature, uint32_t value) override {
    camera_->produce();
    if (camera_->write_time_s > 0.0) camera_->clock->sleep(camera_->write_time_s);
    const auto result = camera_->call("dc1394_feature_set_value", "");
    if (!result.ok() || camera_->swallowed("dc1394_feature_set_value")) return result;
    camera_->recordWrite(feature, value);
    camera_->raw_value[feature] = value;
    return result;
  }
  Dc1394Result absoluteValue(Dc1394Feature feature, double* value) override {
    *value = camera_->absolute_value[feature];
    return Dc1394Result::success();
  }
  Dc1394Result rawValue(Dc1394Feature feature, uint32_t* value) override {
    const auto absolute = camera_->absolute_value.find(feature);
    const auto info = camera_->features.find(feature);
    *value = absolute != camera_->absolute_value.end() && info != camera_->features.end() &&
                     info->second.absolute_capable
                 ? camera_->rawFor(feature, absolute->second)
                 : camera_->raw_value[feature];
    return Dc1394Result::success();
  }
  Dc1394Result setTrigger(const Dc1394Trigger& trigger) override {
    if (!camera_->has_trigger) {
      return Dc1394Result::failure("dc1394_external_trigger_set_power", "Feature not available");
    }
    if (trigger.on && trigger.select_source &&
        std::find(camera_->trigger_sources.begin(), camera_->trigger_sources.end(),
                  trigger.source) == camera_->trigger_sources.end()) {
      return Dc1394Result::failure("dc1394_external_trigger_set_source", "Function not supported");
    }
    const auto result = camera_->call("dc1394_external_trigger_set_power",
                                      std::string("trigger ") + (trigger.on ? "on" : "off"));
    if (result.ok()) {
      camera_->produce();
      camera_->trigger = trigger;
      camera_->produce();
    }
    return result;
  }
  Dc1394Result triggerSources(std::vector<int>* sources) override {
    *sources = camera_->trigger_sources;
    return Dc1394Result::success();
  }
  Dc1394Result loadMemoryChannel(uint32_t channel) override {
    const auto result =
        camera_->call("dc1394_memory_load", "memory channel " + std::to_string(channel));
    if (result.ok()) ++camera_->memory_channel_loads;
    return result;
  }
  Dc1394Result readRegister(uint64_t offset, uint32_t* value) override {
    const auto found = camera_->registers.find(offset);
    if (found == camera_->registers.end()) {
      return Dc1394Result::failure("dc1394_get_control_register", "no such register");
    }
    *value = found->second;
    return Dc1394Result::success();
  }
  Dc1394Result writeRegister(uint64_t offset, uint32_t value) override {
    camera_->calls.push_back("register " + std::to_string(offset) + " = " + std::to_string(value));
    if (camera_->registers.count(offset) > 0 && camera_->read_only_registers.count(offset) == 0) {
      camera_->registers[offset] = value;
    }
    return Dc1394Result::success();
  }
  Dc1394Result setupCapture(int dma_buffers) override {
    const auto result =
        camera_->call("dc1394_capture_setup", "capture " + std::to_string(dma_buffers));
    if (!result.ok()) return result;
    release();
    // Bandwidth: what this camera's packets book, against what is left.
    const int units = camera_->bandwidthUnits();
    if (camera_->iso_bus != nullptr) {
      if (units > camera_->iso_bus->units_free) {
        return Dc1394Result::failure("dc1394_capture_setup", "Could not allocate bandwidth");
      }
      camera_->iso_bus->units_free -= units;
      camera_->booked_units = units;
    }
    if (result.ok()) {
      camera_->produce();
      camera_->capturing = true;
      camera_->dma_buffers = dma_buffers;
      camera_->ring.clear();
      camera_->produce();
    }
    return result;
  }
  Dc1394Result setTransmission(bool on) override {
    const auto result = camera_->call("dc1394_video_set_transmission",
                                      std::string("transmission ") + (on ? "on" : "off"));
    if (result.ok()) {
      camera_->produce();
      camera_->transmitting = on;
      turned_on_ = on;
      camera_->produce();
      if (on && camera_->transmission_time_s > 0.0)
        camera_->clock->sleep(camera_->transmission_time_s);
    }
    return result;
  }
  Dc1394Result dequeue(double timeout_s, Dc1394Image* image, bool* got) override {
    *got = false;
    if (camera_->capture_failures > 0) {
      --camera_->capture_failures;
      return Dc1394Result::failure("dc1394_capture_dequeue", "Generic failure");
    }
    camera_->produce();
    // poll(): wait for a frame in the ring, at most until the deadline.
    const double deadline = camera_->now() + timeout_s;
    while (camera_->ring.empty() && timeout_s > 0.0) {
      const double next = camera_->nextFrameTime();
      if (next > deadline) {
        camera_->clock->sleep(deadline - camera_->now());  // timed out
        camera_->produce();
        return Dc1394Result::success();
      }
      camera_->clock->sleep(std::max(0.0, next - camera_->now()));
      camera_->produce();
    }
    if (camera_->ring.empty()) return Dc1394Result::success();
    const FakeFrame frame = camera_->ring.front();
    camera_->ring.pop_front();
    camera_->delivered.push_back(frame);
    image->bytes = camera_->bytes(frame);
    image->coding = camera_->interleaved && camera_->coding == "mono8" ? "mono16" : camera_->coding;
    image->data_depth = camera_->data_depth;
    image->stamp_s = frame.time_s;
    *got = true;
    return Dc1394Result::success();
  }

 private:
  void release() {
    if (camera_->iso_bus != nullptr) camera_->iso_bus->units_free += camera_->booked_units;
    camera_->booked_units = 0;
  }
  std::shared_ptr<FakeCamera> camera_;
  bool turned_on_ = false;
};

class FakeBus : public Dc1394Bus {
 public:
  struct State {
    std::vector<std::shared_ptr<FakeCamera>> cameras;
    FakeClock* clock = nullptr;
    bool cannot_start = false;
    FakeIsoBus iso;  // every camera on this bus shares it
    int enumerations = 0;
    bool open = false;
  };
  explicit FakeBus(std::shared_ptr<State> state) : state_(std::move(state)) {}

  Dc1394Result open() override {
    if (state_->cannot_start) {
      return Dc1394Result::failure("dc1394_new", "libdc1394 found no FireWire platform");
    }
    state_->open = true;
    return Dc1394Result::success();
  }
  void close() override { state_->open = false; }
  std::string name() const override { return "FireWire bus (/dev/fw-fake)"; }
  Dc1394Result enumerate(std::vector<uint64_t>* guids) override {
    ++state_->enumerations;
    guids->clear();
    for (const auto& camera : state_->cameras) guids->push_back(camera->guid);
    return Dc1394Result::success();
  }
  Dc1394Result openCamera(uint64_t guid, std::unique_ptr<Dc1394Device>* device) override {
    for (const auto& camera : state_->cameras) {
      if (camera->guid == guid) {
        if (camera->clock != nullptr && camera->open_time_s > 0.0) {
          camera->clock->sleep(camera->open_time_s);
        }
        camera->iso_bus = &state_->iso;
        *device = std::make_unique<FakeDevice>(camera);
        return Dc1394Result::success();
      }
    }
    return Dc1394Result::failure("dc1394_camera_new", "no such camera");
  }

 private:
  std::shared_ptr<State> state_;
};

}  // namespace fake
}  // namespace hdr_stereo::camera
