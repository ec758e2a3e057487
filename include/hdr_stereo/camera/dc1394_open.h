#pragma once

// Finding and opening the stereo pair on the bus (camera1394's
// dev_camera1394.cpp open(), with modes.cpp and format7.cpp): the cameras the
// options name, by GUID, each reset (dc1394_camera_state.h) and set to the
// video mode, frame rate, Format7 ROI, packet size (dc1394_format7.h) and ISO speed; capture starts
// later, for all cameras at once (dc1394_capture.h). Errors name the bus, the GUIDs and the failed
// call.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_format7.h"
#include "hdr_stereo/camera/dc1394_frame.h"
#include "hdr_stereo/camera/dc1394_options.h"

namespace hdr_stereo::camera {

struct Dc1394OpenCamera {
  std::unique_ptr<Dc1394Device> device;
  std::string eye;                          // "left", "right" or "interleaved stereo"
  Dc1394PixelFormat format;                 // byte order and colour filter, read on opening
  std::optional<Dc1394PacketPlan> packets;  // Format7: the packet size chosen and its booking
};

// Opens the left and right cameras (or the one interleaved device), in that
// order. Nothing stays open on failure; `error` says what was looked for.
bool openDc1394Cameras(Dc1394Bus& bus, const Dc1394Options& options,
                       std::vector<Dc1394OpenCamera>* cameras, std::string* error);

// "camera GUID 0x... (left, Vendor Model) on FireWire bus (...)", for errors.
std::string describeDc1394Camera(const Dc1394Bus& bus, uint64_t guid, const std::string& eye,
                                 const std::string& model = "");

}  // namespace hdr_stereo::camera
