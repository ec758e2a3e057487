// The realistic preset's effects, each taken back alone (drive_experiment
// --without): each changes the frames, all of them back is the ideal camera.
// Its own file: under AddressSanitizer each render of the realistic preset
// takes about 20 s, and this test is the longest of the sanitizer pass.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "sim_frames_hash.h"

namespace hdr_stereo {
namespace {

using camera::SimStereoCameraOptions;
using sim_test::framesHash;
using sim_test::small;

// Each eye's shutter and gain, frame by frame, under a command every frame
// (a tiny image: only the timing matters).
uint64_t exposureTimeline(camera::SimStereoCameraOptions options) {
  options.width = 16;
  options.height = 16;
  camera::SimStereoCamera sim_camera(sim::shippedScenesDirectory() + "/corner_lamp.yaml", options);
  camera::StereoFrame frame;
  std::string error;
  uint64_t h = sim_test::kFnvOffsetBasis;
  for (int i = 0; i < 60; ++i) {
    sim_camera.commandExposure({i % 3 ? 0.002 : 0.03, i % 2 ? 6.0 : 0.0});
    EXPECT_TRUE(sim_camera.grab(&frame, &error)) << error;
    for (const auto* e : {&*frame.true_exposure, &*frame.true_exposure_right}) {
      const double values[2] = {e->shutter_s, e->gain_db};
      h = sim_test::hashBytes(cv::Mat(1, 2, CV_64F, const_cast<double*>(values)), h);
    }
  }
  return h;
}

TEST(SimPresets, EachEffectIsTakenBackAloneAndUnknownOnesAreNamed) {
  SimStereoCameraOptions realistic;
  camera::applySimCameraPreset(camera::SimCameraPreset::kRealistic, &realistic);
  const SimStereoCameraOptions ideal;
  SimStereoCameraOptions all_back = realistic;
  // Rendered once (the cost above), not once per effect.
  const uint64_t realistic_hash = framesHash("industrial_street", small(realistic));
  const uint64_t realistic_timing = exposureTimeline(realistic);
  const uint64_t realistic_corner_hash = framesHash("corner_lamp", small(realistic));
  for (const auto& effect : camera::simCameraEffects()) {
    SimStereoCameraOptions one = realistic;
    camera::withoutSimCameraEffect(effect, &one);
    // The exposure transitions change when each eye takes a command, not
    // what a settled frame looks like.
    const bool timing = exposureTimeline(one) != realistic_timing;
    // corner_lamp's glossy room and flickering halogen where the street's
    // frames halfway show neither a highlight nor a lamp.
    EXPECT_TRUE(timing || framesHash("industrial_street", small(one)) != realistic_hash ||
                framesHash("corner_lamp", small(one)) != realistic_corner_hash)
        << effect << " changed nothing";
    camera::withoutSimCameraEffect(effect, &all_back);
  }
  // Only the named effect goes: the rest of the preset stays.
  SimStereoCameraOptions no_glare = realistic;
  camera::withoutSimCameraEffect("glare", &no_glare);
  EXPECT_EQ(no_glare.glare.scatteredFraction(), 0.0);
  EXPECT_EQ(no_glare.sensor.response, sim::SensorResponse::kCompanded);
  EXPECT_TRUE(no_glare.rendering.indirect_light);
  // Every effect taken back is the ideal camera.
  EXPECT_EQ(framesHash("shed_drive", small(all_back)), framesHash("shed_drive", small(ideal)));
  EXPECT_EQ(framesHash("corner_lamp", small(all_back)), framesHash("corner_lamp", small(ideal)));
  try {
    camera::withoutSimCameraEffect("lens_flare", &no_glare);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lens_flare"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("glare, motion_blur"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hdr_stereo
