#pragma once

// Format7 packet size and isochronous bandwidth (camera1394's format7.cpp job,
// with what it lacks for two cameras on one bus). A Format7 camera sends one
// packet of format7_packet_size bytes per 125 us cycle (8000 a second), so
// the packet size sets how fast a frame can go; libdc1394 books bandwidth per
// camera from the packet size (dc1394_video_get_bandwidth_usage: bytes / 4 +
// 3 header quadlets, times 1600 Mb/s / iso speed) against the 4915 units a
// cycle the bus has. The camera's recommended packet is usually its largest:
// two of them do not fit one bus. Auto (format7_packet_size 0) takes the
// smallest packet that carries a frame within one period of frame_rate, and
// says, when that does not fit the cameras on the bus, what it needed and
// what fits. The rate itself goes to the FRAME_RATE feature where fitted
// (powered on, manual, absolute), else the packet size sets it.

#include <string>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_options.h"

namespace hdr_stereo::camera {

// Isochronous bandwidth of one bus: units per cycle (one unit is a quadlet's
// time at S1600), cycles per second.
constexpr int kDc1394BusUnitsPerCycle = 4915;
constexpr double kDc1394CyclesPerSecond = 8000.0;

// libdc1394's booking for one camera sending packets of this size at this speed.
int dc1394BandwidthUnits(int packet_bytes, int iso_speed_mbps);
// The largest isochronous payload IEEE 1394 allows at a speed: 1024 bytes at
// S100, doubling with each speed (4096 at S400, 8192 at S800).
int dc1394SpeedMaxPacketBytes(int iso_speed_mbps);
// Frames per second packets of this size carry for a frame of frame_bytes,
// keeping one cycle between frames.
double dc1394PacketRate(long frame_bytes, int packet_bytes);

// The packet size chosen, and what it books on the bus.
struct Dc1394PacketPlan {
  int packet_bytes = 0;
  double rate_hz = 0.0;        // what this packet size carries
  long packets_per_frame = 0;  // cycles one frame takes to send
  int units_per_camera = 0;    // libdc1394's booking
  int units_on_bus = 0;        // for all cameras on the bus
  int cameras_on_bus = 1;
  std::string describe() const;  // "968-byte packets, 980 units per camera, 1960 of 4915 for 2"
};

// The packet size for frame_rate_hz (requested_bytes 0: the smallest that
// carries it; else that size, checked against the camera's unit and maximum),
// and its booking for cameras_on_bus cameras alike. False with `error` saying
// which packet size and bandwidth were needed, what fits (the largest packet
// and the fastest rate at this image size) and what to change (frame_rate,
// the ROI, iso_speed 800 where that would carry it).
bool planDc1394Packets(const Dc1394PacketParameters& camera, double frame_rate_hz,
                       int requested_bytes, int cameras_on_bus, int iso_speed_mbps,
                       Dc1394PacketPlan* plan, std::string* error);

// Sets a Format7 camera's packet size (plan above) and its rate: FRAME_RATE,
// where fitted with absolute control, powered on, manual, at frame_rate_hz.
// The camera must be in its Format7 mode with the ROI set.
bool configureDc1394Format7(Dc1394Device& device, const Dc1394Options& options, int cameras_on_bus,
                            Dc1394PacketPlan* plan, std::string* error);

}  // namespace hdr_stereo::camera
