#pragma once

// What another program (coriander, camera1394, the vendor's tools) may have
// left in a camera, put back before use (camera1394's registers and trigger
// jobs, for the state bracketing depends on): transmission off, the factory
// defaults of memory channel 0, the external trigger off (or as configured),
// the camera's own auto exposure (EXPOSURE) off, GAMMA off so the response is
// linear, BRIGHTNESS (black level) in manual; and how its pixels will arrive:
// Point Grey's IMAGE_DATA_FORMAT register set to IIDC big-endian and read
// back, the Bayer filter from BAYER_TILE_MAPPING or Format7. Point Grey's
// registers are touched only on cameras with Point Grey's vendor ID.

#include <cstdint>
#include <string>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_frame.h"
#include "hdr_stereo/camera/dc1394_options.h"

namespace hdr_stereo::camera {

// Point Grey's registers (offsets from the command base 0xF0F00000). Bit 31
// (IIDC bit 0) says the register is there.
constexpr uint64_t kDc1394ImageDataFormatRegister = 0x1048;   // bit 0: 1 big-, 0 little-endian
constexpr uint64_t kDc1394BayerTileMappingRegister = 0x1040;  // ASCII "RGGB", ...; "YYYY" grey
constexpr uint64_t kDc1394FrameInfoRegister = 0x12F8;         // embedded image information
constexpr uint32_t kDc1394RegisterPresent = 0x80000000u;
// FRAME_INFO's enable bits (IIDC bits 31 down to 22: timestamp, gain, shutter,
// brightness, exposure, white balance, frame counter, ...): the enabled ones
// are embedded as quadlets in this order.
constexpr uint32_t kDc1394EmbedTimestamp = 0x1u;
constexpr uint32_t kDc1394EmbedGain = 0x2u;
constexpr uint32_t kDc1394EmbedShutter = 0x4u;
constexpr uint32_t kDc1394EmbedFrameCounter = 0x40u;

// Before the video mode is set: transmission, memory channel, trigger and the
// features that change the level. False with `error` naming feature and call.
bool resetDc1394CameraState(Dc1394Device& device, const Dc1394Options& options, std::string* error);

// After the video mode is set: byte order (set big-endian where the camera has
// IMAGE_DATA_FORMAT, then read back), colour filter, and embedded SHUTTER and
// GAIN where the camera has FRAME_INFO (big-endian cameras only).
bool readDc1394PixelFormat(Dc1394Device& device, const Dc1394Options& options,
                           Dc1394PixelFormat* format, std::string* error);

}  // namespace hdr_stereo::camera
