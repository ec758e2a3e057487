#include "hdr_stereo/camera/dc1394_format7.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hdr_stereo::camera {
namespace {

// Doublings from the speed to S1600, the speed a bandwidth unit is counted at.
int shiftToS1600(int iso_speed_mbps) {
  switch (iso_speed_mbps) {
    case 100:
      return 4;
    case 200:
      return 3;
    case 800:
      return 1;
    default:
      return 2;  // 400
  }
}

std::string hz(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g Hz", value);
  return text;
}

// A rate rounded down to 0.1 Hz: a rate that fits, said so it still does.
std::string tenths(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f Hz", std::floor(value * 10.0) / 10.0);
  return text;
}

int roundUp(int value, int unit) {
  return (value + unit - 1) / unit * unit;
}

std::string failed(const char* what, const Dc1394Result& result) {
  return std::string(what) + ": " + result.call + " failed: " + result.text;
}

}  // namespace

int dc1394BandwidthUnits(int packet_bytes, int iso_speed_mbps) {
  const int quadlets = (packet_bytes + 3) / 4 + 3;  // the payload and the ISO header
  return quadlets << shiftToS1600(iso_speed_mbps);
}

int dc1394SpeedMaxPacketBytes(int iso_speed_mbps) {
  return 1024 << (4 - shiftToS1600(iso_speed_mbps));
}

double dc1394PacketRate(long frame_bytes, int packet_bytes) {
  if (packet_bytes <= 0 || frame_bytes <= 0) return 0.0;
  const long packets = (frame_bytes + packet_bytes - 1) / packet_bytes;
  return kDc1394CyclesPerSecond / static_cast<double>(packets + 1);
}

std::string Dc1394PacketPlan::describe() const {
  char text[160];
  std::snprintf(text, sizeof(text),
                "%d-byte packets (%s), %d bandwidth units per camera, %d of %d for %d camera%s",
                packet_bytes, hz(rate_hz).c_str(), units_per_camera, units_on_bus,
                kDc1394BusUnitsPerCycle, cameras_on_bus, cameras_on_bus == 1 ? "" : "s");
  return text;
}

bool planDc1394Packets(const Dc1394PacketParameters& camera, double frame_rate_hz,
                       int requested_bytes, int cameras_on_bus, int iso_speed_mbps,
                       Dc1394PacketPlan* plan, std::string* error) {
  const int unit = std::max(1, camera.unit_bytes);
  const int speed_max = dc1394SpeedMaxPacketBytes(iso_speed_mbps);
  const int largest =
      (camera.max_bytes > 0 ? std::min(camera.max_bytes, speed_max) : speed_max) / unit * unit;
  const int n = std::max(1, cameras_on_bus);
  const std::string name = requested_bytes > 0
                               ? "format7_packet_size " + std::to_string(requested_bytes)
                               : std::string("format7_packet_size auto");
  const std::string frame = "a frame of " + std::to_string(camera.frame_bytes) + " bytes";
  if (camera.frame_bytes <= 0) {
    *error = name + ": the camera reports no image size for its Format7 mode";
    return false;
  }
  int packet = requested_bytes;
  if (requested_bytes > 0) {
    if (requested_bytes % unit != 0) {
      *error = name + " is not a multiple of the camera's packet unit, " + std::to_string(unit) +
               " bytes (dc1394_format7_get_packet_parameters)";
      return false;
    }
  } else {
    // One frame within one period, one cycle kept between frames.
    const long packets =
        std::max(1L, static_cast<long>(std::floor(kDc1394CyclesPerSecond / frame_rate_hz)) - 1);
    packet = roundUp(static_cast<int>((camera.frame_bytes + packets - 1) / packets), unit);
  }
  const bool faster_speed_carries =
      iso_speed_mbps < 800 && packet <= dc1394SpeedMaxPacketBytes(800) &&
      n * dc1394BandwidthUnits(packet, 800) <= kDc1394BusUnitsPerCycle;
  const std::string at_speed = " at iso_speed " + std::to_string(iso_speed_mbps) + " Mb/s";
  if (packet > largest) {
    *error = name + ": " + frame + " at " + hz(frame_rate_hz) + " needs " + std::to_string(packet) +
             "-byte packets; the camera's largest" + at_speed + " is " + std::to_string(largest) +
             " bytes (" + hz(dc1394PacketRate(camera.frame_bytes, largest)) +
             "): lower frame_rate or the ROI" +
             (faster_speed_carries ? ", or set iso_speed 800 (1394b), which carries it" : "");
    return false;
  }
  plan->packet_bytes = packet;
  plan->rate_hz = dc1394PacketRate(camera.frame_bytes, packet);
  plan->packets_per_frame = (camera.frame_bytes + packet - 1) / packet;
  plan->units_per_camera = dc1394BandwidthUnits(packet, iso_speed_mbps);
  plan->units_on_bus = n * plan->units_per_camera;
  plan->cameras_on_bus = n;
  if (plan->units_on_bus <= kDc1394BusUnitsPerCycle) return true;
  // The largest packet each camera's share of the bus books.
  const int share = kDc1394BusUnitsPerCycle / n;
  const int quadlets = (share >> shiftToS1600(iso_speed_mbps)) - 3;
  const int fitting = std::min(largest, std::max(0, quadlets * 4) / unit * unit);
  *error = name + ": " + frame + " at " + hz(frame_rate_hz) + " needs " + std::to_string(packet) +
           "-byte packets: " + std::to_string(plan->units_per_camera) +
           " bandwidth units per cycle per camera" + at_speed + ", " +
           std::to_string(plan->units_on_bus) + " for the " + std::to_string(n) +
           " cameras on the bus, which has " + std::to_string(kDc1394BusUnitsPerCycle) +
           "; at most " + std::to_string(fitting) + "-byte packets fit (up to " +
           tenths(dc1394PacketRate(camera.frame_bytes, fitting)) +
           " at this image size): lower frame_rate or the ROI" +
           (faster_speed_carries ? ", or set iso_speed 800 (1394b), which carries it" : "");
  return false;
}

bool configureDc1394Format7(Dc1394Device& device, const Dc1394Options& options, int cameras_on_bus,
                            Dc1394PacketPlan* plan, std::string* error) {
  Dc1394PacketParameters parameters;
  Dc1394Result result = device.format7PacketParameters(options.video_mode, &parameters);
  if (!result.ok()) {
    *error = failed("Format7 packet parameters", result);
    return false;
  }
  if (!planDc1394Packets(parameters, options.frame_rate, options.format7_packet_size,
                         cameras_on_bus, options.iso_speed, plan, error)) {
    return false;
  }
  result = device.setFormat7PacketSize(options.video_mode, plan->packet_bytes);
  if (!result.ok()) {
    *error = failed("Format7 packet size", result);
    return false;
  }
  // The rate: FRAME_RATE where the camera has it in absolute units. Powered
  // on first (a Point Grey camera's defaults leave it off: the packet size
  // alone then sets the rate).
  Dc1394FeatureInfo info;
  result = device.featureInfo(Dc1394Feature::kFrameRate, &info);
  if (!result.ok() || !info.available || !info.absolute_capable) return true;
  if (info.on_off_capable) result = device.setFeaturePower(Dc1394Feature::kFrameRate, true);
  if (result.ok() && info.manual_capable) {
    result = device.setFeatureMode(Dc1394Feature::kFrameRate, true);
  }
  if (result.ok()) result = device.setAbsoluteControl(Dc1394Feature::kFrameRate, true);
  if (result.ok()) {
    result = device.setAbsoluteValue(Dc1394Feature::kFrameRate, options.frame_rate);
  }
  if (!result.ok()) {
    *error = failed("FRAME_RATE", result);
    return false;
  }
  return true;
}

}  // namespace hdr_stereo::camera
