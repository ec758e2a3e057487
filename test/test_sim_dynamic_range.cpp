// Dynamic range of corner_lamp with the lamp on: more than one exposure can
// capture (the paper's Sec. IV-A), while a bracket of five covers the view.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo {
namespace {

constexpr int kDark = 5;         // <= is dark
constexpr int kSaturated = 250;  // >= is saturated

// Pixels neither dark nor saturated.
cv::Mat1b wellExposed(const cv::Mat& image) {
  return (image > kDark) & (image < kSaturated);
}

// Exposure at position f in [0, 1] of the camera's range, log-spaced in
// shutter x gain (shutter first, then gain), as an exposure space would be.
camera::Exposure exposureAt(const camera::ExposureRange& range, double f) {
  const double gain_span = std::pow(10.0, (range.gain_max_db - range.gain_min_db) / 20.0);
  const double shutter_span = range.shutter_max_s / range.shutter_min_s;
  const double product = std::pow(shutter_span * gain_span, f);
  camera::Exposure e;
  if (product <= shutter_span) {
    e.shutter_s = range.shutter_min_s * product;
    e.gain_db = range.gain_min_db;
  } else {
    e.shutter_s = range.shutter_max_s;
    e.gain_db = range.gain_min_db + 20.0 * std::log10(product / shutter_span);
  }
  return e;
}

TEST(CornerLampDynamicRange, NoSingleExposureButFiveDo) {
  camera::SimStereoCameraOptions options;
  options.response_delay_s = 0.0;
  camera::SimStereoCamera cam(sim::shippedScenesDirectory() + "/corner_lamp.yaml", options);
  const camera::ExposureRange range = cam.exposureRange();
  camera::StereoFrame frame;
  std::string error;

  double best_single = 0.0;
  camera::Exposure best_exposure;
  const int kSweep = 41;
  for (int i = 0; i < kSweep; ++i) {
    const camera::Exposure e = exposureAt(range, i / (kSweep - 1.0));
    cam.commandExposure(e);
    ASSERT_TRUE(cam.grab(&frame, &error)) << error;
    const double fraction =
        cv::countNonZero(wellExposed(frame.left)) / static_cast<double>(frame.left.total());
    if (fraction > best_single) {
      best_single = fraction;
      best_exposure = e;
    }
  }

  cv::Mat1b covered(frame.left.size(), uint8_t{0});
  std::printf("bracket of five:");
  for (int i = 0; i < 5; ++i) {
    const camera::Exposure e = exposureAt(range, i / 4.0);
    cam.commandExposure(e);
    ASSERT_TRUE(cam.grab(&frame, &error)) << error;
    const cv::Mat1b good = wellExposed(frame.left);
    covered |= good;
    std::printf(" [%.0f us, %.1f dB: %.1f%%]", e.shutter_s * 1e6, e.gain_db,
                100.0 * cv::countNonZero(good) / good.total());
  }
  const double union_fraction = cv::countNonZero(covered) / static_cast<double>(covered.total());
  std::printf(
      "\nbest single exposure (%.0f us, %.1f dB): %.1f%% of pixels in (5, 250); "
      "union of five: %.1f%%\n",
      best_exposure.shutter_s * 1e6, best_exposure.gain_db, 100.0 * best_single,
      100.0 * union_fraction);
  EXPECT_LE(best_single, 0.70);
  EXPECT_GE(union_fraction, 0.95);
}

}  // namespace
}  // namespace hdr_stereo
