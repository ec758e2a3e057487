#pragma once

// Capturing from the open cameras so that it cannot hang and the eyes stay in
// step (camera1394stereo's read loop, with what it lacks): every wait is
// bounded (poll with a timeout, POLICY_POLL dequeue), the rings are emptied
// before the first pair, and on every grab the eyes' stamps are compared and
// the older frame dropped while they are more than half a period apart.

#include <string>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_open.h"

namespace hdr_stereo::camera {

// The longest a frame may take [s]: the frame being exposed and read out, the
// next one, and the longest shutter. A frame later than that is lost.
double dc1394CaptureTimeout(double frame_period_s, double shutter_max_s);

// Sets up every camera's ring, then switches transmission on for all, one
// right after the other, and empties the rings of what came in between.
// False with `failure` and the index of the camera that failed.
bool startDc1394Capture(std::vector<Dc1394OpenCamera>& cameras, int dma_buffers, size_t* failed,
                        std::string* failure);

// Takes whatever is in the ring without waiting; how many frames that was.
Dc1394Result flushDc1394Ring(Dc1394Device& device, int* dropped);

// One frame from each camera, taken at the same time: the oldest in each
// ring, then, while two stamps are more than half a frame period apart, the
// older frame dropped for that camera's next one (at most max_drops times).
// A frame not there within timeout_s is a failure, as are eyes still apart.
struct Dc1394Frames {
  std::vector<Dc1394Image> images;  // one per camera, in the cameras' order
  int dropped = 0;                  // frames dropped to bring the eyes into step
};
bool dequeueDc1394Frames(std::vector<Dc1394OpenCamera>& cameras, double frame_period_s,
                         double timeout_s, int max_drops, Dc1394Frames* frames, size_t* failed,
                         std::string* failure);

}  // namespace hdr_stereo::camera
