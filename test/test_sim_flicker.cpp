// Mains flicker of lamps: a frame's level follows the lamp's output averaged
// over its shutter, and at a shutter of whole flicker periods it is steady.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace hdr_stereo {
namespace {

constexpr double kHz = 120.0, kDepth = 0.4;

// A matt wall 1 m ahead lit by one lamp beside the camera (no other light),
// flickering at kHz with kDepth; written to a file for the camera.
std::string writeScene(double intensity_cd) {
  const std::string path = testing::TempDir() + "flicker_wall.yaml";
  std::ofstream(path)
      << "frame_rate_hz: 25\n"
         "objects:\n"
         "  - {type: rectangle, name: wall, origin: [1, 3, -2], u: [0, -6, 0], v: [0, 0, 6],\n"
         "     texture: {albedo: 0.5, contrast: 0.3}}\n"
         "lights:\n"
         "  - {type: lamp, name: lamp, position: [0, 0.2, 0.2], intensity_cd: "
      << intensity_cd << ", flicker_hz: " << kHz << ", flicker_depth: " << kDepth
      << "}\n"
         "trajectory: {pose: {position: [0, 0, 0], yaw_deg: 0}}\n";
  return path;
}

// Mean grey level of the left image of each of `frames` frames at `shutter_s`.
std::vector<double> frameMeans(bool flicker, double shutter_s, double intensity_cd, int frames) {
  camera::SimStereoCameraOptions options;  // ideal camera, linear 8-bit output
  options.width = 320;
  options.height = 240;
  options.rendering.flicker = flicker;
  options.initial_exposure = {shutter_s, 0.0};
  camera::SimStereoCamera sim_camera(writeScene(intensity_cd), options);
  std::vector<double> means;
  camera::StereoFrame frame;
  std::string error;
  for (int i = 0; i < frames; ++i) {
    EXPECT_TRUE(sim_camera.grab(&frame, &error)) << error;
    means.push_back(cv::mean(frame.left)[0]);
  }
  return means;
}

TEST(SimFlicker, ShortShuttersSeeTheLampsDepthAndWholePeriodsAverageItOut) {
  // 0.1 ms: the lamp's output at the frame's time, 1 + depth cos(2 pi f t);
  // at 25 Hz a 120 Hz lamp is seen 0.8 of a period further on each frame.
  const double shutter = 1e-4, bright = 5e4;
  const std::vector<double> steady = frameMeans(false, shutter, bright, 10);
  const std::vector<double> flickering = frameMeans(true, shutter, bright, 10);
  double lowest = 1e9, highest = 0.0;
  for (size_t i = 0; i < steady.size(); ++i) {
    ASSERT_GT(steady[i], 60.0);  // exposed, not saturated at the peak
    ASSERT_LT(steady[i] * (1.0 + kDepth), 250.0);
    EXPECT_NEAR(steady[i], steady[0], 0.005 * steady[0]);
    const double t = i / 25.0;
    const double expected = 1.0 + kDepth * std::cos(2.0 * M_PI * kHz * t);
    EXPECT_NEAR(flickering[i] / steady[i], expected, 0.01) << "frame " << i;
    lowest = std::min(lowest, flickering[i]);
    highest = std::max(highest, flickering[i]);
  }
  // Phases 0, 0.2, .., 0.8 of a period: cos from 1 down to cos(0.4 x 2 pi).
  const double swing =
      kDepth * (1.0 - std::cos(0.8 * M_PI)) / (2.0 + kDepth * (1.0 + std::cos(0.8 * M_PI)));
  EXPECT_NEAR((highest - lowest) / (highest + lowest), swing, 0.01);
  // Four whole periods (33.3 ms), a 333 times dimmer lamp for the same
  // level: every frame as the steady lamp's.
  const double periods = 4.0 / kHz;
  const std::vector<double> steady_long = frameMeans(false, periods, bright * 1e-4 / periods, 10);
  const std::vector<double> averaged = frameMeans(true, periods, bright * 1e-4 / periods, 10);
  for (size_t i = 0; i < averaged.size(); ++i) {
    EXPECT_NEAR(averaged[i], steady_long[i], 0.005 * steady_long[i]) << "frame " << i;
  }
}

TEST(SimFlicker, FactorIsTheMeanOfTheRaisedCosineOverTheShutter) {
  // Closed form against a numerical mean over the shutter.
  for (const double start : {0.0, 0.0013, 0.0071}) {
    for (const double shutter : {1e-4, 2e-3, 5e-3, 0.01, 0.025}) {
      double sum = 0.0;
      const int n = 20000;
      for (int k = 0; k < n; ++k) {
        sum += 1.0 + 0.3 * std::cos(2.0 * M_PI * 100.0 * (start + (k + 0.5) / n * shutter));
      }
      EXPECT_NEAR(sim::flickerFactor(100.0, 0.3, start, shutter), sum / n, 1e-6);
    }
  }
  EXPECT_NEAR(sim::flickerFactor(100.0, 0.3, 0.0013, 0.01), 1.0, 1e-12);  // a whole period
  EXPECT_EQ(sim::flickerFactor(0.0, 0.3, 0.0, 1e-3), 1.0);                // steady lamp
}

}  // namespace
}  // namespace hdr_stereo
