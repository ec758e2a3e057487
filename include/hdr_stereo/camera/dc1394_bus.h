#pragma once

// The thin seam between the dc1394 backend's logic and libdc1394: the few calls
// the backend needs, in core types. One real implementation
// (src/camera/dc1394_libdc1394.cpp, the only file that includes <dc1394/dc1394.h>)
// and fakes in the tests. Each call reports which libdc1394 function failed and
// dc1394_error_get_string's text, so that errors can name the call.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_options.h"

// libdc1394's frame structure (dc1394video_frame_t), named here so that only
// dc1394_libdc1394.cpp and its test include <dc1394/dc1394.h>.
struct __dc1394_video_frame;

namespace hdr_stereo::camera {

// Outcome of a libdc1394 call: ok, or the call that failed and why.
struct Dc1394Result {
  std::string call;  // e.g. "dc1394_video_set_mode"; empty on success
  std::string text;  // dc1394_error_get_string() or a description

  bool ok() const { return call.empty(); }
  static Dc1394Result success() { return {}; }
  static Dc1394Result failure(std::string call, std::string text) {
    return {std::move(call), std::move(text)};
  }
};

// The IIDC features the backend drives: the three of the exposure method, and
// those it resets so that nothing but its commands changes the image's level
// (EXPOSURE is the camera's auto-exposure target, GAMMA bends the response,
// BRIGHTNESS is the black level, WHITE_BALANCE scales a colour sensor's
// channels, SHARPNESS changes the texture the matcher sees) or that set and
// tell the real frame rate.
enum class Dc1394Feature {
  kShutter,
  kGain,
  kIris,
  kExposure,
  kGamma,
  kBrightness,
  kWhiteBalance,
  kSharpness,
  kFrameRate
};
// "SHUTTER", "GAIN", "IRIS", "EXPOSURE", "GAMMA", "BRIGHTNESS", "WHITE_BALANCE",
// "SHARPNESS", "FRAME_RATE"
const char* dc1394FeatureName(Dc1394Feature feature);

// What dc1394_feature_get reports about one feature.
struct Dc1394FeatureInfo {
  bool available = false;
  bool manual_capable = false;
  bool auto_capable = false;
  bool on_off_capable = false;
  bool absolute_capable = false;
  uint32_t raw_min = 0;
  uint32_t raw_max = 0;
  double absolute_min = 0.0;  // shutter [s], gain [dB]; valid if absolute_capable
  double absolute_max = 0.0;
};

// One captured frame, its bytes as they came over the bus: CV_8UC1 for 8-bit
// pixels, CV_8UC2 for 16-bit ones (the first byte sent, then the second; which
// is the high byte depends on the camera, see Dc1394PixelFormat). Decoding into
// grey eyes is the backend's (dc1394_frame.h), so that it is tested without a camera.
struct Dc1394Image {
  cv::Mat bytes;
  std::string coding;     // "mono8", "raw8", "mono16", "raw16", "yuv422", or another coding's name
  int data_depth = 8;     // valid bits of each pixel value (dc1394video_frame_t::data_depth)
  double stamp_s = 0;     // arrival of the frame's first packet on the host clock [s]
  int frames_behind = 0;  // frames after it in the ring, as libdc1394 says (juju: always 0)
};

// The IIDC external trigger (mode 0: one frame per edge, exposure by SHUTTER).
struct Dc1394Trigger {
  bool on = false;
  bool select_source = true;  // write the source (only cameras with source selection take it)
  int source = 0;             // trigger input 0..3
  bool rising = true;         // active edge
};

// IEEE OUI of Point Grey (FLIR) Research, the vendor whose registers
// (IMAGE_DATA_FORMAT, BAYER_TILE_MAPPING, FRAME_INFO) the backend uses.
constexpr uint32_t kDc1394PointGreyVendorId = 0x00b09d;

// What a Format7 camera says about packets in the mode it is set to.
struct Dc1394PacketParameters {
  int unit_bytes = 4;         // packet sizes are multiples of this
  int max_bytes = 0;          // at the ISO speed set
  int recommended_bytes = 0;  // the camera's own choice (0: none)
  long frame_bytes = 0;       // image bytes of one frame (ROI x bytes per pixel)
};

// An opened camera. Destruction stops capture and frees it; transmission is
// switched off if this object switched it on.
class Dc1394Device {
 public:
  virtual ~Dc1394Device() = default;
  virtual uint64_t guid() const = 0;
  virtual std::string model() const = 0;  // "vendor model"
  // The vendor's IEEE OUI from the configuration ROM (dc1394camera_t::vendor_id).
  virtual uint32_t vendorId() const = 0;

  virtual Dc1394Result setIsoSpeed(int mbps) = 0;
  // One of dc1394VideoModeNames().
  virtual Dc1394Result setVideoMode(const std::string& mode) = 0;
  // Standard modes only: dc1394_video_set_framerate (Format7 rates are the
  // FRAME_RATE feature's and the packet size's, dc1394_format7.h).
  virtual Dc1394Result setFrameRate(const std::string& mode, double hz) = 0;
  // The rate the camera really runs at [Hz]: the standard mode's rate; in
  // Format7 the FRAME_RATE feature's absolute value, else the mode's frame
  // interval, else the packets per frame at 8000 isochronous cycles per second.
  virtual Dc1394Result frameRate(const std::string& mode, double* hz) = 0;
  // dc1394_format7_set_roi with the camera's recommended packet size.
  virtual Dc1394Result setFormat7(const std::string& mode, const Dc1394Roi& roi,
                                  const std::string& color_coding) = 0;
  // dc1394_format7_get_packet_parameters, _get_recommended_packet_size, and the
  // image bytes of a frame (ROI x dc1394_get_color_coding_bit_size).
  virtual Dc1394Result format7PacketParameters(const std::string& mode,
                                               Dc1394PacketParameters* parameters) = 0;
  // dc1394_format7_set_packet_size.
  virtual Dc1394Result setFormat7PacketSize(const std::string& mode, int bytes) = 0;
  // dc1394_format7_get_color_filter: "rggb", "gbrg", "grbg", "bggr" or "" (none).
  virtual Dc1394Result format7ColorFilter(const std::string& mode, std::string* pattern) = 0;

  virtual Dc1394Result featureInfo(Dc1394Feature feature, Dc1394FeatureInfo* info) = 0;
  // Powers the feature on and puts it in manual (or the camera's auto) mode.
  virtual Dc1394Result setFeatureMode(Dc1394Feature feature, bool manual) = 0;
  virtual Dc1394Result setFeaturePower(Dc1394Feature feature, bool on) = 0;
  virtual Dc1394Result setAbsoluteControl(Dc1394Feature feature, bool on) = 0;
  virtual Dc1394Result setAbsoluteValue(Dc1394Feature feature, double value) = 0;
  virtual Dc1394Result setRawValue(Dc1394Feature feature, uint32_t value) = 0;
  // What the camera holds now (libdc1394 2.2.6's set_absolute_value reports
  // success whatever happens: reading back is the only check).
  virtual Dc1394Result absoluteValue(Dc1394Feature feature, double* value) = 0;
  virtual Dc1394Result rawValue(Dc1394Feature feature, uint32_t* value) = 0;

  virtual Dc1394Result setTrigger(const Dc1394Trigger& trigger) = 0;
  // dc1394_external_trigger_get_supported_sources: the inputs a source can be
  // selected from (0..3); empty when the camera has no source selection.
  virtual Dc1394Result triggerSources(std::vector<int>* sources) = 0;
  // dc1394_memory_load: channel 0 holds the factory defaults.
  virtual Dc1394Result loadMemoryChannel(uint32_t channel) = 0;
  // Control and status registers, offset from the command base (0xF0F00000),
  // for the vendor's registers (Point Grey's IMAGE_DATA_FORMAT, BAYER_TILE_MAPPING).
  virtual Dc1394Result readRegister(uint64_t offset, uint32_t* value) = 0;
  virtual Dc1394Result writeRegister(uint64_t offset, uint32_t value) = 0;

  // dc1394_capture_setup: the DMA ring of dma_buffers frames.
  virtual Dc1394Result setupCapture(int dma_buffers) = 0;
  virtual Dc1394Result setTransmission(bool on) = 0;
  // The oldest frame in the ring, waiting for one at most timeout_s (poll() on
  // the capture file descriptor, then dc1394_capture_dequeue with
  // DC1394_CAPTURE_POLICY_POLL): never blocks longer. `got` is false when no
  // frame came in time; timeout 0 takes only what is already there.
  virtual Dc1394Result dequeue(double timeout_s, Dc1394Image* image, bool* got) = 0;
};

// The FireWire bus as libdc1394 sees it (one dc1394_t context).
class Dc1394Bus {
 public:
  virtual ~Dc1394Bus() = default;
  // dc1394_new; fails when libdc1394 cannot start. Idempotent.
  virtual Dc1394Result open() = 0;
  // Frees the context and every device opened through it must be gone first.
  virtual void close() = 0;
  // What the bus is, for errors: e.g. "FireWire bus (/dev/fw0, /dev/fw1)".
  virtual std::string name() const = 0;
  // dc1394_camera_enumerate: GUIDs of the IIDC cameras present.
  virtual Dc1394Result enumerate(std::vector<uint64_t>* guids) = 0;
  // dc1394_camera_new.
  virtual Dc1394Result openCamera(uint64_t guid, std::unique_ptr<Dc1394Device>* device) = 0;
};

// The real bus, through libdc1394.
std::unique_ptr<Dc1394Bus> makeLibdc1394Bus();

// A captured frame as the backend takes it: bytes copied out of the ring's
// buffer (one or two a pixel, rows `stride` apart; none for other codings),
// coding, data depth, stamp (timestamp, microseconds) and frames_behind.
void libdc1394FrameToImage(const ::__dc1394_video_frame& frame, Dc1394Image* image);

// libdc1394's own split of interleaved stereo frames, the oracle the backend's
// splitDc1394Stereo is tested against: `interleaved` holds the frame's bytes as
// sent (CV_8UC2, W x H, byte 0 then byte 1 of each pixel); `stacked` becomes
// CV_8UC1 W x 2H, byte 0 of every pixel in the top half, byte 1 in the bottom.
Dc1394Result deinterlaceDc1394Stereo(const cv::Mat& interleaved, cv::Mat* stacked);
// Whether the real device maps this video mode name to a libdc1394 mode.
bool libdc1394KnowsVideoMode(const std::string& mode);

}  // namespace hdr_stereo::camera
