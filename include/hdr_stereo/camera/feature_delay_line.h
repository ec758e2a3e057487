#pragma once

// Shutter and gain that take effect on different frames (a camera whose
// SHUTTER needs 3 frames and GAIN 1 shows, two frames after each command,
// the new gain with the old shutter): the faster feature's value is held
// back by the difference, so that each frame shows the shutter and the gain
// of one command. One write per frame, of both features: the slower one's
// newest value, the faster one's of `lead` frames before.

#include <cstdint>
#include <deque>
#include <optional>

#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo::camera {

class FeatureDelayLine {
 public:
  // SHUTTER's and GAIN's delays in frames (each >= 0); equal delays pass
  // every command through as it is.
  void setDelays(int shutter_delay_frames, int gain_delay_frames);
  int lead() const { return lead_; }  // shutter delay - gain delay [frames]

  // Once per grabbed frame, with the command for the frames that follow
  // (empty: none new). The exposure to write now, when it differs from the
  // last one written.
  std::optional<Exposure> onFrame(const std::optional<Exposure>& command);

 private:
  int lead_ = 0;
  std::optional<Exposure> latest_;   // the newest command
  std::deque<Exposure> past_;        // the newest command at each of the last frames, newest last
  std::optional<Exposure> written_;  // the last exposure written
};

}  // namespace hdr_stereo::camera
