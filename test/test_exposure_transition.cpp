// Frames taken mid-transition (exposure_transition.h): told from each eye's
// applied exposure, and on the simulator with every transition effect on
// (eyes out of step, shutter and gain apart, jitter) never merged, probed
// or matched under a wrong exposure tag.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/eval/experiment_rig.h"
#include "hdr_stereo/exposure/exposure_transition.h"

namespace hdr_stereo {
namespace {

using exposure::ExposureTransition;

exposure::ExposureSpace referenceSpace() {
  return exposure::ExposureSpace({20e-6, 0.04, 0.0, 12.0, 1, 4095, 0, 4095}, 0.04);
}

camera::StereoFrame frameOf(camera::Exposure left, std::optional<camera::Exposure> right) {
  camera::StereoFrame frame;
  frame.true_exposure = left;
  frame.true_exposure_right = right;
  return frame;
}

TEST(ExposureTransition, ToldFromEachEyesAppliedExposure) {
  const auto space = referenceSpace();
  const camera::Exposure a = space.toExposure(30.0), b = space.toExposure(95.0);
  EXPECT_EQ(exposure::checkFrameExposure(frameOf(a, a), space).transition,
            ExposureTransition::kNone);
  EXPECT_EQ(exposure::checkFrameExposure(frameOf(b, b), space).transition,
            ExposureTransition::kNone);
  const auto apart = exposure::checkFrameExposure(frameOf(a, b), space);
  EXPECT_EQ(apart.transition, ExposureTransition::kEyesApart);
  EXPECT_NEAR(*apart.left_setting, 30.0, 1e-9);
  EXPECT_NEAR(*apart.right_setting, 95.0, 1e-9);
  // Equal in exposure, not in shutter: the eyes are apart all the same.
  EXPECT_EQ(exposure::checkFrameExposure(frameOf({0.01, 6.0}, camera::Exposure{0.02, 0.0}), space)
                .transition,
            ExposureTransition::kEyesApart);
  // a's shutter with b's gain (b is at 40 ms with gain): off the space's curve.
  const camera::Exposure mixed{a.shutter_s, b.gain_db};
  ASSERT_GT(b.gain_db, 1.0);
  EXPECT_EQ(exposure::checkFrameExposure(frameOf(mixed, mixed), space).transition,
            ExposureTransition::kShutterGainApart);
  // One eye reported: only its own shutter and gain can be told apart.
  EXPECT_EQ(exposure::checkFrameExposure(frameOf(a, std::nullopt), space).transition,
            ExposureTransition::kNone);
  EXPECT_EQ(exposure::checkFrameExposure(frameOf(mixed, std::nullopt), space).transition,
            ExposureTransition::kShutterGainApart);
  // Read-back rounding well under 1 % is one exposure.
  EXPECT_EQ(exposure::checkFrameExposure(
                frameOf(a, camera::Exposure{a.shutter_s * 1.003, a.gain_db}), space)
                .transition,
            ExposureTransition::kNone);
}

bool exposedAt(const std::optional<camera::Exposure>& eye, const camera::Exposure& wanted) {
  return eye && std::abs(eye->shutter_s - wanted.shutter_s) <= 1e-9 * wanted.shutter_s + 1e-12 &&
         std::abs(eye->gain_db - wanted.gain_db) <= 1e-9;
}

// The simulator with the realistic preset's transition effects (and only
// those, at a size that renders fast), bracketing under the adaptive
// scheduler: probes on consecutive frames, then cycles.
TEST(ExposureTransition, SimFramesAreNeverMergedOrProbedUnderAWrongTag) {
  eval::RigOptions options;
  options.scene = "corner_lamp";
  options.width = 64;
  options.height = 48;
  for (const auto& effect : camera::simCameraEffects()) {
    if (effect != "feature_delays" && effect != "command_jitter" && effect != "eye_phase") {
      options.without.push_back(effect);
    }
  }
  eval::ExperimentRig rig(options);
  std::map<std::string, int> seen;  // frames by what really happened
  int merged = 0, probed = 0, wrong = 0;
  for (int i = 0; i < 400; ++i) {
    const auto frame = rig.step();
    const auto& label = rig.lastLabel();
    // The truth: the simulator's state, which the test reads and the rule
    // sees only through the frame's per-eye exposures.
    const bool eyes_apart = !exposedAt(frame.true_exposure_right, *frame.true_exposure);
    const auto& l = *frame.true_exposure;
    const bool off_curve = l.shutter_s < rig.space().shutterMax() * 0.99 && l.gain_db > 0.01;
    ++seen[eyes_apart ? "eyes_apart" : off_curve ? "shutter_gain_apart" : "steady"];
    if (eyes_apart) {
      EXPECT_EQ(rig.lastExposure().transition, ExposureTransition::kEyesApart) << "frame " << i;
    }
    const bool merges = label.merge.merges();
    const bool probes = label.sample_index >= 0;
    merged += merges;
    probed += probes;
    // Before the first command is in force: the initial exposure, untagged.
    if ((!merges && !probes) || !label.effective_setting) continue;
    const camera::Exposure tagged = rig.space().toExposure(*label.effective_setting);
    const bool right_tag =
        exposedAt(frame.true_exposure, tagged) && exposedAt(frame.true_exposure_right, tagged);
    wrong += !right_tag;
    EXPECT_TRUE(right_tag) << "frame " << i << (merges ? " merged" : "")
                           << (probes ? " probed" : "") << " as setting "
                           << *label.effective_setting << ", exposed at " << l.shutter_s << " s "
                           << l.gain_db << " dB left, " << frame.true_exposure_right->shutter_s
                           << " s " << frame.true_exposure_right->gain_db << " dB right";
    if (probes) rig.matchAndReport(frame);
  }
  // The scenario has what the rule is for, and the rule leaves frames to merge.
  EXPECT_GE(seen["eyes_apart"], 30) << "eyes apart";
  EXPECT_GE(seen["shutter_gain_apart"], 5) << "shutter and gain apart";
  EXPECT_GE(merged, 150);
  EXPECT_EQ(wrong, 0);
  RecordProperty("eyes_apart", seen["eyes_apart"]);
  RecordProperty("shutter_gain_apart", seen["shutter_gain_apart"]);
  RecordProperty("merged", merged);
  RecordProperty("probed", probed);
}

}  // namespace
}  // namespace hdr_stereo
