// The limit probe across camera faults: frames that never come (dropped, a
// stall, a reconnect) and frames not exposed at their command (the camera did
// not take it), in the middle of a probe, for the paper's settling probe and
// the adaptive consecutive one. A probe is completed or restarted; it never
// yields limits from partial data without saying so, and no sample is taken
// from a frame at another setting than its own.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include <opencv2/core.hpp>

#include "exposure_test_camera.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"

namespace hdr_stereo::exposure {
namespace {

using test::kFramePeriod;
using test::kSpanDb;
using test::sceneMask;
using test::stampOf;

constexpr double kDelay = 0.2;  // the simulator's response delay [s]

// N at setting e at time t: a peak at 40 before `change_s`, at 70 after.
struct Scene {
  double change_s = 1e9;
  double count(double e, double t) const {
    const double best = t < change_s ? 40.0 : 70.0;
    return 50000.0 * std::exp(-(e - best) * (e - best) / 450.0);
  }
};

struct Sample {
  int frame;
  int index;
  double truth;  // the setting the frame was really exposed at
};

struct FaultyRun {
  std::vector<Sample> samples;
  std::vector<ProbeResult> results;
  std::vector<int> result_frames;
  int relabelled = 0;  // frames whose label was corrected
};

// Frames 0 .. frames-1 through the camera, except `lost` ones (never
// delivered). As camera_node does: a frame whose true setting is not its
// label's goes to onExposureNotTaken; N (and masks, adaptive) are computed
// from the true setting and come back at once.
FaultyRun runFaulty(ExposureScheduler& scheduler, int frames, const std::set<int>& lost,
                    const std::set<int>& ignored_commands = {}, const Scene& scene = {}) {
  FaultyRun out;
  test::DelayedCamera camera(kDelay, ignored_commands);
  const bool adaptive = scheduler.config().limits == LimitsMode::kAdaptive;
  for (int k = 0; k < frames; ++k) {
    if (lost.count(k)) continue;
    const double t = stampOf(k);
    FramePlan plan = scheduler.onFrame(t);
    const auto truth = camera.effectiveAt(t);
    if (truth && plan.frame.effective_setting &&
        std::abs(*truth - *plan.frame.effective_setting) > 1e-9) {
      scheduler.onExposureNotTaken(t, *truth, &plan);
      ++out.relabelled;
    }
    if (truth) {
      EXPECT_DOUBLE_EQ(*plan.frame.effective_setting, *truth) << "frame " << k << " mislabelled";
    }
    if (plan.frame.sample_index >= 0) {
      EXPECT_TRUE(truth) << "sample frame " << k << " before any command";
      out.samples.push_back({k, plan.frame.sample_index, truth.value_or(-1.0)});
    }
    if (truth && adaptive) {
      const stereo::ValidMask mask = sceneMask(*truth);
      scheduler.onValidity(t, mask.count(), &mask);
    } else if (truth && plan.frame.sample_index >= 0) {
      scheduler.onValidCount(t, static_cast<uint32_t>(scene.count(*truth, t)));
    }
    if (plan.command) camera.command(t, *plan.command);
    if (auto result = scheduler.takeProbeResult()) {
      out.results.push_back(*result);
      out.result_frames.push_back(k);
    }
  }
  return out;
}

SchedulerConfig paperConfig() {
  SchedulerConfig config;
  config.limits = LimitsMode::kPaper;
  config.response_delay_s = kDelay;
  return config;
}

SchedulerConfig adaptiveConfig() {
  SchedulerConfig config;
  config.limits = LimitsMode::kAdaptive;
  config.response_delay_s = kDelay;
  config.min_valid_count = 10;  // the test scene has 100 pixels
  return config;
}

// The samples of the probe that produced the first result: the last one of
// each index before it.
std::map<int, Sample> finalSamples(const FaultyRun& r) {
  std::map<int, Sample> last;
  for (const auto& s : r.samples) {
    if (!r.result_frames.empty() && s.frame > r.result_frames[0]) break;
    last[s.index] = s;
  }
  return last;
}

// The adaptive mode's first probe: the eight probe settings, then a second
// frame at the middle one (the re-draw rate's pair).
std::vector<double> adaptiveFirstProbeSettings() {
  std::vector<double> settings = probeSettings(8);
  settings.push_back(settings[settings.size() / 2]);
  return settings;
}

void expectSamplesAtTheirSettings(const FaultyRun& r, const std::vector<double>& settings) {
  for (const auto& s : r.samples) {
    ASSERT_LT(static_cast<size_t>(s.index), settings.size()) << "sample from frame " << s.frame;
    EXPECT_DOUBLE_EQ(s.truth, settings[s.index])
        << "sample " << s.index << " taken from frame " << s.frame << " exposed at " << s.truth;
  }
}

TEST(ProbeGapsPaper, AShortGapOnlyDelaysTheProbeAndGivesTheSameLimits) {
  ExposureScheduler clean(paperConfig(), kFramePeriod, kSpanDb);
  const FaultyRun reference = runFaulty(clean, 100, {});
  ASSERT_EQ(reference.results.size(), 1u);
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  // Frames 14 and 15 lost: the probe is at its third setting then.
  const FaultyRun r = runFaulty(scheduler, 100, {14, 15});
  ASSERT_EQ(r.results.size(), 1u);
  const ProbeResult& result = r.results[0];
  EXPECT_TRUE(result.limits_updated) << result.status;
  EXPECT_EQ(result.restarts, 0);
  EXPECT_EQ(scheduler.probeRestarts(), 0);
  for (const auto& sample : result.samples) EXPECT_TRUE(sample.valid_count);
  EXPECT_DOUBLE_EQ(result.limits.min, reference.results[0].limits.min);
  EXPECT_DOUBLE_EQ(result.limits.max, reference.results[0].limits.max);
  expectSamplesAtTheirSettings(r, probeSettings(8));
}

TEST(ProbeGapsPaper, AGapLongerThanTheSampleTimeoutRestartsTheProbe) {
  // A 2 s outage (a stall or a reconnect) from frame 20, in the middle of the
  // probe, across which the scene changes: the peak moves from 40 to 70.
  Scene scene;
  scene.change_s = stampOf(45);
  std::set<int> lost;
  for (int k = 20; k < 70; ++k) lost.insert(k);
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  const FaultyRun r = runFaulty(scheduler, 150, lost, {}, scene);
  ASSERT_GE(r.results.size(), 1u);
  const ProbeResult& result = r.results[0];
  EXPECT_TRUE(result.limits_updated) << result.status;
  EXPECT_EQ(result.restarts, 1);
  EXPECT_NE(result.status.find("probe restarted 1 time(s): frames missing"), std::string::npos)
      << result.status;
  // Every sample of the result is from after the gap ...
  const auto final_samples = finalSamples(r);
  ASSERT_EQ(final_samples.size(), 8u);
  for (const auto& [index, sample] : final_samples) EXPECT_GE(sample.frame, 70) << index;
  // ... so the limits are those of the scene after the change alone.
  Scene after;
  after.change_s = -1.0;
  ExposureScheduler clean(paperConfig(), kFramePeriod, kSpanDb);
  const FaultyRun reference = runFaulty(clean, 100, {}, {}, after);
  ASSERT_EQ(reference.results.size(), 1u);
  EXPECT_DOUBLE_EQ(result.limits.min, reference.results[0].limits.min);
  EXPECT_DOUBLE_EQ(result.limits.max, reference.results[0].limits.max);
  expectSamplesAtTheirSettings(r, probeSettings(8));
}

TEST(ProbeGapsPaper, ASampleAtACommandNotTakenIsTakenAgainAtItsSetting) {
  ExposureScheduler clean(paperConfig(), kFramePeriod, kSpanDb);
  const FaultyRun reference = runFaulty(clean, 100, {});
  ASSERT_EQ(reference.results.size(), 1u);
  // The probe's third command (setting 28.6) is not taken.
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  const FaultyRun r = runFaulty(scheduler, 120, {}, {3});
  ASSERT_GE(r.relabelled, 1);
  EXPECT_EQ(scheduler.commandsNotTaken(), 1);
  ASSERT_GE(r.results.size(), 1u);
  EXPECT_TRUE(r.results[0].limits_updated) << r.results[0].status;
  EXPECT_DOUBLE_EQ(r.results[0].limits.min, reference.results[0].limits.min);
  EXPECT_DOUBLE_EQ(r.results[0].limits.max, reference.results[0].limits.max);
  expectSamplesAtTheirSettings(r, probeSettings(8));
}

TEST(ProbeGapsPaper, AFixedSettingNotTakenIsSentAgain) {
  SchedulerConfig config = paperConfig();
  config.mode = ExposureMode::kFixed;
  config.fixed_setting = 60.0;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  test::DelayedCamera camera(kDelay, {1}, 10.0);  // the one command fixed mode sends is lost
  std::optional<double> last_truth;
  for (int k = 0; k < 40; ++k) {
    FramePlan plan = scheduler.onFrame(stampOf(k));
    const auto truth = camera.effectiveAt(stampOf(k));
    if (truth && plan.frame.effective_setting && *truth != *plan.frame.effective_setting) {
      scheduler.onExposureNotTaken(stampOf(k), *truth, &plan);
    }
    if (plan.command) camera.command(stampOf(k), *plan.command);
    last_truth = truth;
  }
  ASSERT_TRUE(last_truth);
  EXPECT_DOUBLE_EQ(*last_truth, 60.0) << "the command was never sent again";
  EXPECT_EQ(scheduler.commandsNotTaken(), 1);
}

TEST(ProbeGapsAdaptive, AProbeFrameLostRestartsTheProbe) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  // The first probe's frames are 5 .. 13 (one setting a frame, and a second
  // frame at the middle setting for the re-draw rate); frame 8 is lost.
  const FaultyRun r = runFaulty(scheduler, 60, {8});
  ASSERT_GE(r.results.size(), 1u);
  const ProbeResult& result = r.results[0];
  EXPECT_TRUE(result.limits_updated) << result.status;
  EXPECT_EQ(result.restarts, 1);
  EXPECT_NE(result.status.find("probe restarted 1 time(s): frames missing"), std::string::npos)
      << result.status;
  EXPECT_EQ(result.covered_count, 100u);
  const auto final_samples = finalSamples(r);
  ASSERT_EQ(final_samples.size(), 9u);
  for (const auto& [index, sample] : final_samples) EXPECT_GT(sample.frame, 8) << index;
  expectSamplesAtTheirSettings(r, adaptiveFirstProbeSettings());
}

TEST(ProbeGapsAdaptive, AGapInTheCycleRestartsNothing) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  const FaultyRun r = runFaulty(scheduler, 60, {30, 31});  // after the probe, in the cycle
  ASSERT_GE(r.results.size(), 1u);
  EXPECT_TRUE(r.results[0].limits_updated);
  EXPECT_EQ(scheduler.probeRestarts(), 0);
}

// The frame is there but at another exposure (a command not taken, or
// taken late): that setting alone is commanded again after the probe's
// others, not the whole probe.
TEST(ProbeGapsAdaptive, AProbeFrameNotAtItsSettingIsTakenAgain) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  // Commands 1 .. 8 are the first probe's; the third is not taken.
  const FaultyRun r = runFaulty(scheduler, 60, {}, {3});
  EXPECT_GE(r.relabelled, 1);
  EXPECT_EQ(scheduler.commandsNotTaken(), 1);
  ASSERT_GE(r.results.size(), 1u);
  EXPECT_TRUE(r.results[0].limits_updated) << r.results[0].status;
  EXPECT_EQ(r.results[0].restarts, 0);
  EXPECT_EQ(scheduler.probeRestarts(), 0);
  EXPECT_EQ(r.results[0].covered_count, 100u);
  expectSamplesAtTheirSettings(r, adaptiveFirstProbeSettings());
}

TEST(ProbeGapsAdaptive, AProbeThatKeepsLosingFramesSaysSoAndKeepsTheSettings) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  std::set<int> lost;
  for (int k = 2; k < 200; k += 3) lost.insert(k);  // every third frame
  const FaultyRun r = runFaulty(scheduler, 200, lost);
  ASSERT_GE(r.results.size(), 1u);
  const ProbeResult& result = r.results[0];
  EXPECT_FALSE(result.limits_updated) << result.status;
  EXPECT_NE(result.status.find("valid mask missing"), std::string::npos) << result.status;
  EXPECT_NE(result.status.find("probe restarted 3 time(s): frames missing"), std::string::npos)
      << result.status;
  EXPECT_TRUE(result.cycle_settings.empty());
  expectSamplesAtTheirSettings(r, adaptiveFirstProbeSettings());
}

}  // namespace
}  // namespace hdr_stereo::exposure
