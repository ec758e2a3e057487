// The coverage prober: greedy set cover over probe frames' valid masks, its
// fill rules, and (the acceptance of the adaptive limits) on the six Middlebury scenes
// relit at 100:1, 1000:1 and 10000:1, the five settings it chooses from an
// 8-setting probe against the plain bracket of five over the full range and
// against everything a 41-setting sweep reaches together.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/exposure/coverage_prober.h"
#include "hdr_stereo/exposure/cycle_pattern.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/limit_prober.h"
#include "hdr_stereo/sim/image_scene.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_merge.h"

namespace hdr_stereo::exposure {
namespace {

// A 10 x 1 mask with pixels [from, to) set.
stereo::ValidMask band(int from, int to) {
  stereo::DisparityImage image;
  image.disparity = cv::Mat(1, 10, CV_32FC1, cv::Scalar(std::nanf("")));
  for (int x = from; x < to; ++x) image.disparity.at<float>(0, x) = 1.0f;
  return stereo::validMaskOf(image);
}

TEST(ValidMask, PacksOneBitPerPixelAndCountsUnions) {
  const stereo::ValidMask a = band(0, 6), b = band(4, 10);
  EXPECT_EQ(a.bits.size(), 2u);
  EXPECT_EQ(a.count(), 6u);
  EXPECT_TRUE(a.test(5, 0));
  EXPECT_FALSE(a.test(6, 0));
  EXPECT_EQ(stereo::countNew(a, b), 4u);
  stereo::ValidMask u = a;
  stereo::unite(&u, b);
  EXPECT_EQ(u.count(), 10u);
  stereo::ValidMask other = band(0, 6);
  other.width = 5;
  other.height = 2;
  EXPECT_THROW(stereo::unite(&u, other), std::invalid_argument);
}

TEST(ValidMask, IntersectsAndSubtracts) {
  const stereo::ValidMask a = band(0, 6), b = band(4, 10);
  stereo::ValidMask both = a, only_a = a;
  stereo::intersect(&both, b);
  stereo::subtract(&only_a, b);
  EXPECT_EQ(both.count(), 2u);  // pixels 4 and 5
  EXPECT_TRUE(both.test(4, 0));
  EXPECT_FALSE(both.test(3, 0));
  EXPECT_EQ(only_a.count(), 4u);  // pixels 0 .. 3
  EXPECT_TRUE(only_a.test(3, 0));
  EXPECT_FALSE(only_a.test(4, 0));
  // The unused bits of the last byte stay 0 (count() relies on it).
  EXPECT_EQ(only_a.bits.back(), 0u);
  stereo::ValidMask other = band(0, 6);
  other.width = 5;
  other.height = 2;
  EXPECT_THROW(stereo::intersect(&both, other), std::invalid_argument);
  EXPECT_THROW(stereo::subtract(&only_a, other), std::invalid_argument);
}

TEST(CoverageProber, TheLastPickExploresTheUnmeasuredSettingsBetweenNeighbours) {
  // Picks 30 (7 pixels), 0 (2 new), 90 (1 new): 90 adds least, so its slot
  // explores; between neighbouring chosen settings one probe spacing (30)
  // apart lies 15, which no probe frame measured; 30 and 90 are two spacings
  // apart (60 between them was measured and not chosen).
  const stereo::ValidMask m0 = band(0, 3), m1 = band(2, 9), m2 = band(3, 9), m3 = band(9, 10);
  const std::vector<CoverageSample> samples = {{0, &m0}, {30, &m1}, {60, &m2}, {90, &m3}};
  const CoverageChoice choice = chooseCoverageSettings(samples, 3, 1);
  ASSERT_EQ(choice.settings, (std::vector<double>{0, 30, 90}));
  EXPECT_EQ(choice.exploring_setting, 90.0);
  EXPECT_EQ(choice.explored, (std::vector<double>{15}));
  EXPECT_NE(choice.status.find("the slot at 90 explores 15"), std::string::npos) << choice.status;
  // One slot has nothing to keep beside it: no exploring.
  EXPECT_TRUE(chooseCoverageSettings(samples, 1, 1).explored.empty());
}

TEST(CoverageProber, PicksTheSettingsWhoseUnionIsLargestNotTheLargestCounts) {
  // Two big overlapping settings and a small one that sees what they miss.
  const stereo::ValidMask m0 = band(0, 3), m1 = band(2, 9), m2 = band(3, 9), m3 = band(9, 10);
  const std::vector<CoverageSample> samples = {{0, &m0}, {30, &m1}, {60, &m2}, {90, &m3}};
  const CoverageChoice choice = chooseCoverageSettings(samples, 3, 1);
  ASSERT_EQ(choice.covering.size(), 3u);
  EXPECT_EQ(choice.covering[0], 30.0);  // most pixels first
  EXPECT_EQ(choice.covered_count, 10u);
  EXPECT_EQ(choice.settings, (std::vector<double>{0, 30, 90}));  // 60 adds nothing new
  EXPECT_FALSE(choice.fell_back_to_full_range);
}

TEST(CoverageProber, FillsSpareSlotsWithUsefulSettingsThenBetweenUsefulNeighbours) {
  const stereo::ValidMask none = band(0, 0), a = band(0, 8), b = band(0, 9), c = band(5, 10);
  // Probe grid 0, 25, 50, 75, 100: only 50 .. 100 see anything.
  const std::vector<CoverageSample> samples = {
      {0, &none}, {25, &none}, {50, &a}, {75, &b}, {100, &c}};
  const CoverageChoice cover = chooseCoverageSettings(samples, 3, 1);
  EXPECT_EQ(cover.covering, (std::vector<double>{75, 100}));
  EXPECT_EQ(cover.settings, (std::vector<double>{50, 75, 100}));  // 50: redundant but useful
  // Then between useful neighbours; where two gaps' ends see as much, the wider first.
  const CoverageChoice five = chooseCoverageSettings(samples, 5, 1);
  EXPECT_EQ(five.settings, (std::vector<double>{50, 62.5, 75, 87.5, 100}));
  // One useful setting: the rest around it, within half a probe spacing.
  const std::vector<CoverageSample> one = {{0, &none}, {25, &none}, {50, &a}, {75, &none}};
  const CoverageChoice around = chooseCoverageSettings(one, 3, 1);
  EXPECT_EQ(around.settings, (std::vector<double>{43.75, 50, 56.25}));
}

TEST(CoverageProber, SpareSlotsGoBetweenStrongSettingsBeforeAWeakOne) {
  // A noisy camera: 50 sees a little, all of it seen by 75 as well; 75 and
  // 100 both see much. A frame between 75 and 100 sees at least what both
  // ends do (7 pixels), more than the weak probed setting's 3, and is another
  // draw of the pixels most frames see.
  const stereo::ValidMask none = band(0, 0), weak = band(0, 3), strong = band(0, 9),
                          top = band(2, 10);
  const std::vector<CoverageSample> samples = {
      {0, &none}, {25, &none}, {50, &weak}, {75, &strong}, {100, &top}};
  const CoverageChoice choice = chooseCoverageSettings(samples, 3, 1);
  EXPECT_EQ(choice.covering, (std::vector<double>{75, 100}));  // 50 adds nothing new
  EXPECT_EQ(choice.settings, (std::vector<double>{75, 87.5, 100}));
  // Closer frames are worth less (half a spacing: half of the 7), still more than 50's 3.
  const CoverageChoice five = chooseCoverageSettings(samples, 5, 1);
  EXPECT_EQ(five.settings, (std::vector<double>{75, 81.25, 87.5, 93.75, 100}));
}

// A 100 x 10 mask with pixel x set where keep(x).
template <typename Keep>
stereo::ValidMask maskWhere(Keep keep) {
  stereo::DisparityImage image;
  image.disparity = cv::Mat(10, 100, CV_32FC1, cv::Scalar(std::nanf("")));
  for (int x = 0; x < 1000; ++x) {
    if (keep(x)) image.disparity.at<float>(x / 100, x % 100) = 1.0f;
  }
  return stereo::validMaskOf(image);
}

TEST(CoverageProber, APixelCountsOnlyWhereItIsBestExposed) {
  // Probe grid 0, 25, 50. 0 matches every pixel, 50 matches 4 .. 9 and 25
  // 5 .. 9: at 0 those six are seen darkest, with the most noise in their
  // matches; they count at 50 (the highest setting that matches them) and
  // 25 (one spacing below). 0 keeps 0 .. 3, which nothing brighter sees.
  const stereo::ValidMask all = band(0, 10), mid = band(5, 10), top = band(4, 10);
  const std::vector<CoverageSample> samples = {{0, &all}, {25, &mid}, {50, &top}};
  const CoverageChoice one = chooseCoverageSettings(samples, 1, 1);
  EXPECT_EQ(one.settings, (std::vector<double>{50}));  // counted everywhere, 0 would win
  EXPECT_EQ(one.covered_count, 6u);                    // the frame's own valid pixels
  const CoverageChoice two = chooseCoverageSettings(samples, 2, 1);
  EXPECT_EQ(two.covering, (std::vector<double>{50, 0}));
  EXPECT_EQ(two.covered_count, 10u);
}

TEST(CoverageProber, OnANoisyCameraNewPixelsComeFirstThenAnotherFrameOfTheScene) {
  // 50, 75 and 100 can all match pixels 0 .. 899; each frame misses a tenth
  // of them (its noise: a different tenth each). 25 alone sees 20 more. The
  // probe took two frames at 75. Each pixel counts where it is best exposed:
  // 75 and 100 keep theirs, 50 only the 90 that 100 misses.
  const stereo::ValidMask none = maskWhere([](int) { return false; });
  const stereo::ValidMask weak = maskWhere([](int x) { return x >= 900 && x < 920; });
  const stereo::ValidMask m50 = maskWhere([](int x) { return x < 900 && x % 10 != 3; });
  const stereo::ValidMask m75 = maskWhere([](int x) { return x < 900 && x % 10 != 5; });
  const stereo::ValidMask again = maskWhere([](int x) { return x < 900 && x % 10 != 1; });
  const stereo::ValidMask m100 = maskWhere([](int x) { return x < 900 && x % 10 != 7; });
  const std::vector<CoverageSample> samples = {{0, &none}, {25, &weak},  {50, &m50},
                                               {75, &m75}, {75, &again}, {100, &m100}};
  // The two frames at 75 share 720 of their 810 pixels each: another frame
  // finds a pixel one frame found with a chance of 8/9.
  const auto rate = redrawRate(samples, 1);
  ASSERT_TRUE(rate);
  EXPECT_DOUBLE_EQ(*rate, 720.0 / 810.0);
  EXPECT_FALSE(redrawRate({{50, &m50}, {75, &m75}, {100, &m100}}, 1));  // no pair
  // 75, then 100 (the 90 pixels 75 misses), then 25's 20 pixels, seen by no
  // other setting: with a floor of 1 a surface worth the third frame (the
  // map takes every frame, so a repeat draws nothing new there).
  const CoverageChoice choice = chooseCoverageSettings(samples, 3, 1);
  EXPECT_DOUBLE_EQ(choice.redraw_rate, *rate);
  EXPECT_EQ(choice.settings, (std::vector<double>{25, 75, 100}));
  EXPECT_EQ(choice.covered_count, 920u);
  // With a floor above 25's 20 pixels no third frame is expected to find
  // 21 (another draw of the scene finds about 17): the set cover and its
  // spare-slot rule, a frame between the two strong settings.
  const CoverageChoice above = chooseCoverageSettings(samples, 3, 21);
  EXPECT_DOUBLE_EQ(above.redraw_rate, 1.0);
  EXPECT_EQ(above.settings, (std::vector<double>{75, 87.5, 100}));
  EXPECT_EQ(above.covered_count, 900u);
  // With five frames: the weak setting, then further draws of the scene at
  // the settings that see it best; 50 sees too few of its pixels best.
  const CoverageChoice five = chooseCoverageSettings(samples, 5, 1);
  EXPECT_EQ(five.settings, (std::vector<double>{25, 75, 75, 100, 100}));
  // Without the noise (the two frames at 75 alike), the set cover chooses:
  // the weak setting's 20 pixels are the only new ones.
  const stereo::ValidMask all = maskWhere([](int x) { return x < 900; });
  const std::vector<CoverageSample> exact = {{0, &none}, {25, &weak}, {50, &all},
                                             {75, &all}, {75, &all},  {100, &all}};
  ASSERT_TRUE(redrawRate(exact, 1));
  EXPECT_DOUBLE_EQ(*redrawRate(exact, 1), 1.0);
  const CoverageChoice cover = chooseCoverageSettings(exact, 3, 1);
  EXPECT_DOUBLE_EQ(cover.redraw_rate, 1.0);
  EXPECT_EQ(cover.covering, (std::vector<double>{75, 25}));
  // Too few pixels in the pair to measure the rate: the set cover.
  EXPECT_FALSE(redrawRate(samples, 811));
  EXPECT_DOUBLE_EQ(chooseCoverageSettings(samples, 3, 811).redraw_rate, 1.0);
}

// The scheduler takes the next probe's second frame at covering[0]: the
// setting whose frame matched most, whichever rule chose.
TEST(CoverageProber, TheFirstPickIsTheSettingThatMatchedMost) {
  const stereo::ValidMask a = band(0, 3), b = band(2, 8), c = band(7, 10), again = band(3, 8);
  // No pair: the set cover.
  const CoverageChoice cover = chooseCoverageSettings({{0, &a}, {50, &b}, {100, &c}}, 3, 1);
  EXPECT_DOUBLE_EQ(cover.redraw_rate, 1.0);
  ASSERT_FALSE(cover.covering.empty());
  EXPECT_DOUBLE_EQ(cover.covering.front(), 50);
  // A pair at 50 with a rate below 1: the expected coverage.
  const CoverageChoice expected =
      chooseCoverageSettings({{0, &a}, {50, &b}, {50, &again}, {100, &c}}, 3, 1);
  EXPECT_LT(expected.redraw_rate, 1.0);
  ASSERT_FALSE(expected.covering.empty());
  EXPECT_DOUBLE_EQ(expected.covering.front(), 50);
  // Nothing valid: no pick.
  const stereo::ValidMask none = band(0, 0);
  EXPECT_TRUE(chooseCoverageSettings({{0, &none}, {50, &none}}, 3, 1).covering.empty());
}

TEST(CoverageProber, NothingValidFallsBackToTheFullRangeAndMissingMasksAreSkipped) {
  const stereo::ValidMask none = band(0, 0), some = band(0, 4);
  const CoverageChoice empty = chooseCoverageSettings({{0, &none}, {50, &none}}, 3, 1);
  EXPECT_TRUE(empty.fell_back_to_full_range);
  EXPECT_EQ(empty.settings, (std::vector<double>{0, 50, 100}));
  const CoverageChoice skip = chooseCoverageSettings({{0, nullptr}, {50, &some}}, 1, 1);
  EXPECT_EQ(skip.settings, (std::vector<double>{50}));
  const CoverageChoice floor = chooseCoverageSettings({{0, &some}}, 1, 5);  // 4 < min_gain
  EXPECT_TRUE(floor.fell_back_to_full_range);
}

// ---- Middlebury, relit ----

struct Coverage {
  double adaptive = 0.0, bracket = 0.0, sweep_union = 0.0, sweep_merge = 0.0;
};

class RelitMiddlebury {
 public:
  RelitMiddlebury(const std::string& name, double ratio, camera::SimCameraPreset preset)
      : sensor_(sensorOf(preset)) {
    sim::ImageSceneOptions options;
    options.contrast_ratio = ratio;
    scene_ = std::make_unique<sim::ImageScene>(
        sim::ImageScene::load(std::string(HDR_STEREO_DATA_DIR) + "/middlebury/" + name, options));
    truth_ = scene_->leftDisparity();
    known_ = cv::countNonZero(truth_ > 0.0f);
  }

  stereo::DisparityImage frameAt(double setting) {
    const auto exposure = space_.toExposure(setting);
    cv::Mat1b left, right;
    scene_->expose(sensor_, exposure.shutter_s, exposure.gain_db, frame_++, &left, &right);
    return matcher_.compute(left, right);
  }
  // Pixels with known truth whose disparity is valid and within 2 px of it.
  cv::Mat1b good(const cv::Mat& disparity) const {
    cv::Mat1b mask(truth_.size(), uint8_t{0});
    for (int y = 0; y < truth_.rows; ++y) {
      for (int x = 0; x < truth_.cols; ++x) {
        const float d = disparity.at<float>(y, x), t = truth_(y, x);
        mask(y, x) = t > 0.0f && !std::isnan(d) && std::abs(d - t) <= 2.0f ? 255 : 0;
      }
    }
    return mask;
  }
  double fraction(const cv::Mat1b& good) const {
    return static_cast<double>(cv::countNonZero(good)) / known_;
  }
  double mergedGood(const std::vector<double>& settings) {
    std::vector<stereo::DisparityImage> set;
    for (double s : settings) set.push_back(frameAt(s));
    return fraction(good(stereo::mergeByConfidence(set).disparity));
  }
  int known() const { return known_; }

 private:
  // The preset's sensor (response, PRNU, DSNU, dark current); an image scene
  // has no lens or motion, so glare and blur do not apply.
  static sim::SensorParameters sensorOf(camera::SimCameraPreset preset) {
    camera::SimStereoCameraOptions options;
    camera::applySimCameraPreset(preset, &options);
    return options.sensor;
  }
  static camera::ExposureRange simRange() {
    camera::ExposureRange range = camera::SimStereoCameraOptions().exposure_range;
    range.shutter_max_s = 0.04;  // the simulator caps the shutter at its 25 Hz frame period
    return range;
  }
  std::unique_ptr<sim::ImageScene> scene_;
  cv::Mat1f truth_;
  int known_ = 0;
  sim::SensorModel sensor_;
  ExposureSpace space_{simRange(), 0.04};
  stereo::BlockMatcher matcher_;
  uint64_t frame_ = 0;
};

Coverage measure(const std::string& name, double ratio, camera::SimCameraPreset preset,
                 std::vector<double>* chosen, double* redraw) {
  RelitMiddlebury scene(name, ratio, preset);
  Coverage c;
  // The adaptive probe: 8 settings over the full range, one frame each, and
  // (as from the scheduler's second probe on) a second frame at the setting
  // that matched most, for the re-draw rate.
  std::vector<stereo::ValidMask> masks;
  std::vector<double> probe = probeSettings(8);
  for (double s : probe) masks.push_back(stereo::validMaskOf(scene.frameAt(s)));
  size_t most = 0;
  for (size_t i = 1; i < masks.size(); ++i) {
    if (masks[i].count() > masks[most].count()) most = i;
  }
  probe.push_back(probe[most]);
  masks.push_back(stereo::validMaskOf(scene.frameAt(probe[most])));
  std::vector<CoverageSample> samples;
  for (size_t i = 0; i < probe.size(); ++i) samples.push_back({probe[i], &masks[i]});
  const CoverageChoice choice =
      chooseCoverageSettings(samples, 5, SchedulerConfig().min_valid_count);
  *chosen = choice.settings;
  *redraw = choice.redraw_rate;
  c.adaptive = scene.mergedGood(*chosen);
  c.bracket = scene.mergedGood(CyclePattern(CyclePatternType::kRampUpDown, 5).settings({}));
  std::vector<stereo::DisparityImage> sweep;
  cv::Mat1b any_good;
  for (double s : probeSettings(41)) {
    sweep.push_back(scene.frameAt(s));
    const cv::Mat1b g = scene.good(sweep.back().disparity);
    any_good = any_good.empty() ? g : (any_good | g);
  }
  c.sweep_union = scene.fraction(any_good);
  c.sweep_merge = scene.fraction(scene.good(stereo::mergeByConfidence(sweep).disparity));
  return c;
}

class RelitRatio : public testing::TestWithParam<std::tuple<camera::SimCameraPreset, double>> {};

TEST_P(RelitRatio, FiveCoverageSettingsBeatTheFullBracketAndNearTheSweep) {
  const auto [preset, ratio] = GetParam();
  Coverage sum;
  int scenes = 0;
  std::printf(
      "%s %.0f:1 | scene | adaptive settings | re-draw rate | good: adaptive, full bracket, "
      "41-sweep union, 41-sweep merge | adaptive / union\n",
      camera::toString(preset).c_str(), ratio);
  for (const char* name : {"Aloe", "Art", "Books", "Cloth1", "Dolls", "Moebius"}) {
    std::vector<double> chosen;
    double redraw = 1.0;
    const Coverage c = measure(name, ratio, preset, &chosen, &redraw);
    std::string settings;
    for (double s : chosen) settings += std::to_string(static_cast<int>(std::lround(s))) + " ";
    std::printf("%s %.0f:1 | %-7s | %s| %.3f | %.1f%% %.1f%% %.1f%% %.1f%% | %.3f\n",
                camera::toString(preset).c_str(), ratio, name, settings.c_str(), redraw,
                100 * c.adaptive, 100 * c.bracket, 100 * c.sweep_union, 100 * c.sweep_merge,
                c.adaptive / c.sweep_union);
    sum.adaptive += c.adaptive;
    sum.bracket += c.bracket;
    sum.sweep_union += c.sweep_union;
    sum.sweep_merge += c.sweep_merge;
    ++scenes;
  }
  std::printf("%s %.0f:1 | mean    | | %.1f%% %.1f%% %.1f%% %.1f%% | %.3f\n",
              camera::toString(preset).c_str(), ratio, 100 * sum.adaptive / scenes,
              100 * sum.bracket / scenes, 100 * sum.sweep_union / scenes,
              100 * sum.sweep_merge / scenes, sum.adaptive / sum.sweep_union);
  EXPECT_GE(sum.adaptive, sum.bracket);
  EXPECT_GE(sum.adaptive, 0.92 * sum.sweep_union);
}

INSTANTIATE_TEST_SUITE_P(SixDevScenes, RelitRatio,
                         testing::Combine(testing::Values(camera::SimCameraPreset::kIdeal,
                                                          camera::SimCameraPreset::kRealistic),
                                          testing::Values(100.0, 1000.0, 10000.0)));

}  // namespace
}  // namespace hdr_stereo::exposure
