#include "hdr_stereo/camera/dc1394_open.h"

#include <algorithm>

#include "hdr_stereo/camera/dc1394_camera_state.h"
#include "hdr_stereo/camera/dc1394_format7.h"

namespace hdr_stereo::camera {
namespace {

struct Wanted {
  uint64_t guid;
  std::string eye;
};

std::vector<Wanted> wantedCameras(const Dc1394Options& options) {
  if (options.interleaved) return {{*parseDc1394Guid(options.guid), "interleaved stereo"}};
  return {{*parseDc1394Guid(options.left_guid), "left"},
          {*parseDc1394Guid(options.right_guid), "right"}};
}

std::string lookedFor(const std::vector<Wanted>& wanted) {
  std::string text = "looked for";
  for (size_t i = 0; i < wanted.size(); ++i) {
    text += (i == 0 ? " GUID " : ", GUID ") + formatDc1394Guid(wanted[i].guid) + " (" +
            wanted[i].eye + ")";
  }
  return text;
}

std::string present(const std::vector<uint64_t>& guids) {
  if (guids.empty()) return "no IIDC camera answered";
  std::string text = "present:";
  for (size_t i = 0; i < guids.size(); ++i) {
    text += (i == 0 ? " " : ", ") + formatDc1394Guid(guids[i]);
  }
  return text;
}

bool configure(Dc1394Device& device, const Dc1394Options& options, int cameras_on_bus,
               Dc1394OpenCamera* camera, std::string* failure) {
  if (!resetDc1394CameraState(device, options, failure)) return false;
  const bool format7 = options.video_mode.rfind("format7_", 0) == 0;
  Dc1394Result result = device.setIsoSpeed(options.iso_speed);
  if (result.ok()) result = device.setVideoMode(options.video_mode);
  if (result.ok() && format7) {
    result =
        device.setFormat7(options.video_mode, options.format7_roi, options.format7_color_coding);
  }
  if (result.ok() && !format7) result = device.setFrameRate(options.video_mode, options.frame_rate);
  if (!result.ok()) {
    *failure = result.call + " failed: " + result.text;
    return false;
  }
  if (format7) {
    Dc1394PacketPlan plan;
    if (!configureDc1394Format7(device, options, cameras_on_bus, &plan, failure)) return false;
    camera->packets = plan;
  }
  return readDc1394PixelFormat(device, options, &camera->format, failure);
}

}  // namespace

std::string describeDc1394Camera(const Dc1394Bus& bus, uint64_t guid, const std::string& eye,
                                 const std::string& model) {
  return "camera GUID " + formatDc1394Guid(guid) + " (" + eye +
         (model.empty() ? "" : ", " + model) + ") on " + bus.name();
}

bool openDc1394Cameras(Dc1394Bus& bus, const Dc1394Options& options,
                       std::vector<Dc1394OpenCamera>* cameras, std::string* error) {
  cameras->clear();
  const std::vector<Wanted> wanted = wantedCameras(options);
  Dc1394Result result = bus.open();
  if (!result.ok()) {
    *error = "no FireWire bus or libdc1394 could not start: " + result.call +
             " failed: " + result.text + " (" + lookedFor(wanted) + ")";
    return false;
  }
  std::vector<uint64_t> guids;
  result = bus.enumerate(&guids);
  if (!result.ok()) {
    *error = "cannot list the cameras on the " + bus.name() + ": " + result.call +
             " failed: " + result.text + " (" + lookedFor(wanted) + ")";
    return false;
  }
  std::vector<Wanted> missing;
  for (const auto& camera : wanted) {
    if (std::find(guids.begin(), guids.end(), camera.guid) == guids.end()) {
      missing.push_back(camera);
    }
  }
  if (!missing.empty()) {
    *error = "no IIDC camera found on the " + bus.name() + ": " + lookedFor(missing) + "; " +
             present(guids);
    return false;
  }
  std::vector<Dc1394OpenCamera> opened;
  for (const auto& camera : wanted) {
    Dc1394OpenCamera open;
    open.eye = camera.eye;
    result = bus.openCamera(camera.guid, &open.device);
    if (!result.ok() || open.device == nullptr) {
      *error = describeDc1394Camera(bus, camera.guid, camera.eye) + ": " + result.call +
               " failed: " + result.text;
      return false;  // `opened` closes what was opened so far
    }
    std::string failure;
    if (!configure(*open.device, options, static_cast<int>(wanted.size()), &open, &failure)) {
      *error =
          describeDc1394Camera(bus, camera.guid, camera.eye, open.device->model()) + ": " + failure;
      return false;
    }
    opened.push_back(std::move(open));
  }
  *cameras = std::move(opened);
  return true;
}

}  // namespace hdr_stereo::camera
