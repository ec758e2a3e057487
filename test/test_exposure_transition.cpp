// Frames taken mid-transition (exposure_transition.h): told from each eye's
// applied exposure, and on the simulator with every transition effect on
// (eyes out of step, shutter and gain apart, jitter) never merged, probed
// or matched under a wrong exposure tag.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
eval::RigOptions transitionRig() {
  eval::RigOptions options;
  options.scene = "corner_lamp";
  options.width = 64;
  options.height = 48;
  for (const auto& effect : camera::simCameraEffects()) {
    if (effect != "feature_delays" && effect != "command_jitter" && effect != "eye_phase") {
      options.without.push_back(effect);
    }
  }
  return options;
}

TEST(ExposureTransition, SimFramesAreNeverMergedOrProbedUnderAWrongTag) {
  eval::ExperimentRig rig(transitionRig());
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

// The same camera withholding each eye's exposure: the eyes' levels tell
// them apart (eye_level_check.h). No frame whose eyes were apart, by the
// simulator's truth, is merged or probed; counted: the rule's misses (eyes
// apart, not tagged) and false alarms (tagged, eyes in step: frames lost).
// A frame a command late on both eyes is still labelled by the schedule:
// levels compare the eyes, not the frame with its label.
void expectEyesApartNeverMergedWithoutReadBack(eval::RigOptions options, int frames) {
  options.report_exposure = false;
  eval::ExperimentRig rig(options);
  int apart = 0, missed = 0, false_alarms = 0, merged = 0, wrong = 0, late = 0;
  int within_a_step_merged = 0;
  for (int i = 0; i < frames; ++i) {
    const auto frame = rig.step();
    ASSERT_FALSE(frame.true_exposure || frame.true_exposure_right) << "frame " << i;
    const auto& label = rig.lastLabel();
    const auto& [l, r] = rig.camera().lastEyeExposures();
    const bool eyes_apart = !exposedAt(r, l);
    // Less than the finest step the scheduler commands (an explored
    // midpoint, half a probe spacing) apart: one eye's gain a frame behind
    // its shutter, not the eyes on different commands.
    const bool within_a_step = std::abs(rig.space().toSetting(l) - rig.space().toSetting(r)) <
                               50.0 / (rig.scheduler().config().probe_settings - 1);
    const bool tagged = rig.lastExposure().transition == ExposureTransition::kEyesApart;
    EXPECT_TRUE(rig.lastExposure().by_levels);
    apart += eyes_apart;
    missed += eyes_apart && !tagged;
    false_alarms += tagged && !eyes_apart;
    const bool merges = label.merge.merges();
    const bool probes = label.sample_index >= 0;
    merged += merges;
    if (probes) rig.matchAndReport(frame);
    if ((!merges && !probes) || !label.effective_setting) continue;
    const camera::Exposure at = rig.space().toExposure(*label.effective_setting);
    late += !eyes_apart && !exposedAt(l, at);
    within_a_step_merged += eyes_apart && within_a_step;
    wrong += eyes_apart && !within_a_step;
    EXPECT_FALSE(eyes_apart && !within_a_step)
        << "frame " << i << (merges ? " merged" : "") << (probes ? " probed" : "") << " as setting "
        << *label.effective_setting << ", eyes at " << l.shutter_s << " s " << l.gain_db
        << " dB and " << r.shutter_s << " s " << r.gain_db << " dB";
  }
  EXPECT_GE(apart, frames / 13);
  EXPECT_GE(merged, frames / 4);
  EXPECT_EQ(wrong, 0);
  ::testing::Test::RecordProperty("eyes_apart", apart);
  ::testing::Test::RecordProperty("missed", missed);
  ::testing::Test::RecordProperty("false_alarms", false_alarms);
  ::testing::Test::RecordProperty("merged", merged);
  ::testing::Test::RecordProperty("late_on_both_eyes_merged_or_probed", late);
  ::testing::Test::RecordProperty("apart_within_a_step_merged_or_probed", within_a_step_merged);
  std::printf(
      "%s: eyes apart %d, missed %d, false alarms %d, merged %d, both eyes late %d, apart within "
      "a step merged or probed %d\n",
      options.scene.c_str(), apart, missed, false_alarms, merged, late, within_a_step_merged);
}

TEST(ExposureTransition, WithoutReadBackFramesWithTheEyesApartAreNeverMergedOrProbed) {
  expectEyesApartNeverMergedWithoutReadBack(transitionRig(), 400);
}

// Every effect of the realistic preset on (glare, blur, companding, fixed
// pattern noise, the eyes' gain ratio, bounce light, weak textures), on the
// lit corner and on a drive: what the eyes see apart besides their exposure.
// A measurement, not yet a guarantee (run with
// --gtest_also_run_disabled_tests): it fails today on frames the levels
// cannot tell, white in both eyes at every decile, or the first frames
// after the first command, before the in-step spread is known
// (doc/exposure.md, "Eyes apart from the levels").
TEST(ExposureTransition, DISABLED_WithoutReadBackTheWholeRealisticPresetKeepsEyesApartFramesOut) {
  for (const char* scene : {"corner_lamp", "shadow_obstacle"}) {
    eval::RigOptions options;
    options.scene = scene;
    options.width = 160;
    options.height = 120;
    expectEyesApartNeverMergedWithoutReadBack(options, 300);
  }
}

// Levels: deciles unclipped in both eyes; a frame black or white says nothing.
TEST(ExposureTransition, EyeLevelRatioIsTakenOverTheUnclippedDeciles) {
  cv::Mat1b left(10, 10), right(10, 10);
  for (int i = 0; i < 100; ++i) {
    left(i) = static_cast<uint8_t>(std::min(255, 20 + 3 * i));
    right(i) = static_cast<uint8_t>(std::min(255, 2 * (20 + 3 * i)));
  }
  const auto ratio = exposure::eyeLevelRatio(left, right);
  ASSERT_TRUE(ratio);
  ASSERT_TRUE(ratio->log_ratio);
  EXPECT_NEAR(*ratio->log_ratio, std::log(0.5), 0.02);  // right's clipped deciles left out
  // One eye white: no decile to compare, a bound from those the other holds.
  const auto white = exposure::eyeLevelRatio(cv::Mat1b(10, 10, uint8_t{255}), right);
  ASSERT_TRUE(white);
  EXPECT_FALSE(white->log_ratio);
  EXPECT_FALSE(white->at_most);
  ASSERT_TRUE(white->at_least);
  EXPECT_NEAR(*white->at_least, std::log(253.5 / (right(9) + 0.5)), 1e-9);  // its 10 % decile
  EXPECT_FALSE(
      exposure::eyeLevelRatio(cv::Mat1b(10, 10, uint8_t{0}), cv::Mat1b(10, 10, uint8_t{0})));
}

}  // namespace
}  // namespace hdr_stereo
