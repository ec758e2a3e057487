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

namespace hdr_stereo {
namespace camera {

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

// The IIDC features the exposure method drives.
enum class Dc1394Feature { kShutter, kGain, kIris };
const char* dc1394FeatureName(Dc1394Feature feature);  // "SHUTTER", "GAIN", "IRIS"

// What dc1394_feature_get reports about one feature.
struct Dc1394FeatureInfo {
  bool available = false;
  bool manual_capable = false;
  bool auto_capable = false;
  bool absolute_capable = false;
  uint32_t raw_min = 0;
  uint32_t raw_max = 0;
  double absolute_min = 0.0;  // shutter [s], gain [dB]; valid if absolute_capable
  double absolute_max = 0.0;
};

// One captured frame. Interleaved stereo comes back deinterlaced: the first
// bytes of each pixel stacked above the second ones (CV_8UC1, twice the height).
struct Dc1394Image {
  cv::Mat image;       // CV_8UC1 or CV_16UC1 (host byte order)
  double stamp_s = 0;  // frame's wall-clock capture time [s] (dc1394 timestamp)
};

// An opened camera. Destruction stops capture and frees it.
class Dc1394Device {
 public:
  virtual ~Dc1394Device() = default;
  virtual uint64_t guid() const = 0;
  virtual std::string model() const = 0;  // "vendor model"

  virtual Dc1394Result setIsoSpeed(int mbps) = 0;
  // One of dc1394VideoModeNames().
  virtual Dc1394Result setVideoMode(const std::string& mode) = 0;
  // Standard modes: dc1394_video_set_framerate; Format7: the FRAME_RATE feature.
  virtual Dc1394Result setFrameRate(const std::string& mode, double hz) = 0;
  virtual Dc1394Result setFormat7(const std::string& mode, const Dc1394Roi& roi,
                                  const std::string& color_coding) = 0;

  virtual Dc1394Result featureInfo(Dc1394Feature feature, Dc1394FeatureInfo* info) = 0;
  // Powers the feature on and puts it in manual (or the camera's auto) mode.
  virtual Dc1394Result setFeatureMode(Dc1394Feature feature, bool manual) = 0;
  virtual Dc1394Result setAbsoluteControl(Dc1394Feature feature, bool on) = 0;
  virtual Dc1394Result setAbsoluteValue(Dc1394Feature feature, double value) = 0;
  virtual Dc1394Result setRawValue(Dc1394Feature feature, uint32_t value) = 0;

  // dc1394_capture_setup and transmission on.
  virtual Dc1394Result startCapture(int dma_buffers) = 0;
  // Blocks for the next frame; deinterlace_stereo splits 16-bit stereo pixels.
  virtual Dc1394Result capture(bool deinterlace_stereo, Dc1394Image* image) = 0;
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

// What the real device does with interleaved stereo frames, exposed so that it
// is tested without a camera: `interleaved` holds the frame's bytes as sent
// (CV_8UC2, W x H, byte 0 then byte 1 of each pixel); `stacked` becomes CV_8UC1
// W x 2H, byte 0 of every pixel in the top half, byte 1 in the bottom half.
Dc1394Result deinterlaceDc1394Stereo(const cv::Mat& interleaved, cv::Mat* stacked);
// Whether the real device maps this video mode name to a libdc1394 mode.
bool libdc1394KnowsVideoMode(const std::string& mode);

}  // namespace camera
}  // namespace hdr_stereo
