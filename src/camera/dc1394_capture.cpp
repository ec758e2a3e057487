#include "hdr_stereo/camera/dc1394_capture.h"

#include <cmath>
#include <cstdio>

namespace hdr_stereo::camera {
namespace {

std::string milliseconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f ms", s * 1e3);
  return text;
}

bool next(Dc1394Device& device, double timeout_s, Dc1394Image* image, std::string* failure) {
  bool got = false;
  const Dc1394Result result = device.dequeue(timeout_s, image, &got);
  if (!result.ok()) {
    *failure = result.call + " failed: " + result.text;
    return false;
  }
  if (!got) {
    *failure = "no frame within " + milliseconds(timeout_s) +
               " (poll on the capture file descriptor timed out: camera stalled, trigger "
               "without edges, or transmission switched off)";
  }
  return got;
}

}  // namespace

double dc1394CaptureTimeout(double frame_period_s, double shutter_max_s) {
  return 2.0 * frame_period_s + shutter_max_s;
}

bool startDc1394Capture(std::vector<Dc1394OpenCamera>& cameras, int dma_buffers, size_t* failed,
                        std::string* failure) {
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Dc1394Result result = cameras[i].device->setupCapture(dma_buffers);
    if (!result.ok()) {
      *failed = i;
      *failure = result.call + " failed: " + result.text;
      // Bandwidth is booked here: say what this camera asked for.
      if (cameras[i].packets) *failure += " (Format7: " + cameras[i].packets->describe() + ")";
      return false;
    }
  }
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Dc1394Result result = cameras[i].device->setTransmission(true);
    if (!result.ok()) {
      *failed = i;
      *failure = result.call + " failed: " + result.text;
      return false;
    }
  }
  for (size_t i = 0; i < cameras.size(); ++i) {
    int dropped = 0;
    const Dc1394Result result = flushDc1394Ring(*cameras[i].device, &dropped);
    if (!result.ok()) {
      *failed = i;
      *failure = result.call + " failed: " + result.text;
      return false;
    }
  }
  return true;
}

Dc1394Result flushDc1394Ring(Dc1394Device& device, int* dropped) {
  *dropped = 0;
  for (;;) {
    Dc1394Image image;
    bool got = false;
    const Dc1394Result result = device.dequeue(0.0, &image, &got);
    if (!result.ok() || !got) return result;
    ++*dropped;
  }
}

bool dequeueDc1394Frames(std::vector<Dc1394OpenCamera>& cameras, double frame_period_s,
                         double timeout_s, int max_drops, Dc1394Frames* frames, size_t* failed,
                         std::string* failure) {
  frames->images.assign(cameras.size(), Dc1394Image());
  frames->dropped = 0;
  for (size_t i = 0; i < cameras.size(); ++i) {
    if (!next(*cameras[i].device, timeout_s, &frames->images[i], failure)) {
      *failed = i;
      return false;
    }
  }
  if (cameras.size() < 2) return true;
  for (;;) {
    size_t oldest = 0, newest = 0;
    for (size_t i = 1; i < cameras.size(); ++i) {
      if (frames->images[i].stamp_s < frames->images[oldest].stamp_s) oldest = i;
      if (frames->images[i].stamp_s > frames->images[newest].stamp_s) newest = i;
    }
    const double apart = frames->images[newest].stamp_s - frames->images[oldest].stamp_s;
    if (apart <= 0.5 * frame_period_s) return true;
    if (frames->dropped >= max_drops) {
      *failed = oldest;
      *failure = "the eyes are still " + milliseconds(apart) + " apart after dropping " +
                 std::to_string(frames->dropped) +
                 " frames (more than half a frame period): the cameras do not run at the same "
                 "rate; use an external trigger";
      return false;
    }
    ++frames->dropped;
    if (!next(*cameras[oldest].device, timeout_s, &frames->images[oldest], failure)) {
      *failed = oldest;
      return false;
    }
  }
}

}  // namespace hdr_stereo::camera
