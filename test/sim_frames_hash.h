#pragma once

// What the simulator's preset tests share: a hash of a scene's frames at a
// short and a long exposure, to tell bit for bit whether two camera options
// render the same.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo::sim_test {

constexpr uint64_t kFnvOffsetBasis = 1469598103934665603ull;

// FNV-1a over the bytes of a matrix, continuing from `h`.
inline uint64_t hashBytes(const cv::Mat& m, uint64_t h = kFnvOffsetBasis) {
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  const auto* p = c.ptr<uint8_t>();
  for (size_t i = 0; i < c.total() * c.elemSize(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// Hash of frames of `scene` at a short and a long exposure, halfway along the
// trajectory: images, ground-truth depth and luminance of both eyes.
inline uint64_t framesHash(const std::string& scene,
                           const camera::SimStereoCameraOptions& options) {
  camera::SimStereoCamera sim_camera(sim::shippedScenesDirectory() + "/" + scene + ".yaml",
                                     options);
  camera::StereoFrame frame;
  std::string error;
  const uint64_t half =
      static_cast<uint64_t>(sim_camera.trajectoryDuration() / 2 / sim_camera.framePeriod());
  sim_camera.skipFrames(half);
  uint64_t h = kFnvOffsetBasis;
  for (const double shutter : {0.002, 0.04}) {
    sim_camera.commandExposure({shutter, 6.0});
    for (int i = 0; i < 6; ++i) EXPECT_TRUE(sim_camera.grab(&frame, &error)) << error;
    h = hashBytes(frame.left, h);
    h = hashBytes(frame.right, h);
    h = hashBytes(sim_camera.groundTruthDepth(), h);
    h = hashBytes(sim_camera.leftLuminance(), h);
    h = hashBytes(sim_camera.rightLuminance(), h);
  }
  return h;
}

// At 320x240, to keep the tests quick.
inline camera::SimStereoCameraOptions small(camera::SimStereoCameraOptions options) {
  options.width = 320;
  options.height = 240;
  return options;
}

}  // namespace hdr_stereo::sim_test
