#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <map>
#include <set>

#include <opencv2/core.hpp>

#include "exposure_test_camera.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"

namespace hdr_stereo::exposure {
namespace {

using test::DelayedCamera;
using test::kFramePeriod;
using test::kSpanDb;
using test::sceneMask;
using test::stampOf;

// The paper's limit probe (SchedulerConfig's default is the adaptive one).
SchedulerConfig paperConfig() {
  SchedulerConfig config;
  config.limits = LimitsMode::kPaper;
  return config;
}

struct ScheduledRun {
  std::vector<FramePlan> plans;
  std::vector<ProbeResult> results;
};

// Runs `frames` frames; N of each probe sample comes back at once from `curve`
// unless `curve` is empty.
ScheduledRun run(ExposureScheduler& scheduler, int frames,
                 const std::function<double(double)>& curve = {}, int first_frame = 0) {
  ScheduledRun out;
  for (int k = first_frame; k < first_frame + frames; ++k) {
    FramePlan plan = scheduler.onFrame(stampOf(k));
    if (plan.frame.sample_index >= 0 && curve) {
      EXPECT_TRUE(scheduler.onValidCount(
          stampOf(k), static_cast<uint32_t>(curve(*plan.frame.commanded_setting))));
    }
    if (auto result = scheduler.takeProbeResult()) out.results.push_back(*result);
    out.plans.push_back(plan);
  }
  return out;
}

double peakCurve(double e) {
  return 50000.0 * std::exp(-(e - 40) * (e - 40) / 450.0);
}

TEST(ExposureScheduler, OneProbeTakesAboutEightSettleTimes) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  const ScheduledRun r = run(scheduler, 100, peakCurve);
  std::vector<double> sample_stamps;
  for (size_t k = 0; k < r.plans.size(); ++k) {
    if (r.plans[k].frame.sample_index >= 0) {
      EXPECT_EQ(r.plans[k].frame.sample_index, static_cast<int>(sample_stamps.size()));
      EXPECT_TRUE(r.plans[k].frame.settled);
      EXPECT_EQ(r.plans[k].frame.role, FrameRole::kProbe);
      sample_stamps.push_back(stampOf(k));
    }
  }
  ASSERT_EQ(sample_stamps.size(), 8u);
  // The probe's first command goes out after frame 0.
  const double duration = sample_stamps.back() - stampOf(0);
  std::cout << "probe of 8 settings: " << duration << " s for settle time 0.2 s\n";
  EXPECT_GE(duration, 8 * 0.2);
  EXPECT_LE(duration, 8 * (0.2 + kFramePeriod) + 1e-9);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_TRUE(r.results[0].limits_updated);
  EXPECT_NEAR(r.results[0].limits.min, 15.0, 4.0);
  EXPECT_NEAR(r.results[0].limits.max, 65.0, 4.0);
}

TEST(ExposureScheduler, TwentyFiveHzCameraCyclesAFullSetOfFiveAtFiveHz) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  const ScheduledRun r = run(scheduler, 125, peakCurve);  // 5 s: one probe, then cycling
  const auto limits = scheduler.limits();
  const auto settings = CyclePattern(CyclePatternType::kRampUpDown, 5).settings(limits);
  // From the second cycle period after the probe (the first cycle command goes
  // out with the last probe sample, before its N is in), for one second.
  size_t first = 0;
  while (first < r.plans.size() && r.plans[first].frame.sample_index != 7) ++first;
  first += 10;
  ASSERT_LT(first + 25, r.plans.size());
  std::map<double, int> per_second;
  int full_sets = 0;
  std::set<double> current;
  for (size_t k = first; k < first + 25; ++k) {
    ASSERT_TRUE(r.plans[k].command) << "cycling commands every frame";
    ++per_second[*r.plans[k].command];
    current.insert(*r.plans[k].command);
    if ((k - first) % 5 == 4) {
      full_sets += current.size() == 5;
      current.clear();
    }
  }
  EXPECT_EQ(full_sets, 5);  // 5 full sets in 1 s
  ASSERT_EQ(per_second.size(), 5u);
  for (double s : settings) EXPECT_EQ(per_second[s], 5) << "setting " << s;
}

TEST(ExposureScheduler, ProbesEveryProbePeriodAndFramesAreLabelled) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  const ScheduledRun r = run(scheduler, 25 * 16, peakCurve);
  std::vector<double> probe_starts;
  bool was_probe = false;
  for (size_t k = 1; k < r.plans.size(); ++k) {
    const auto& frame = r.plans[k].frame;
    const bool probe_frame = frame.role == FrameRole::kProbe;
    if (probe_frame && !was_probe) probe_starts.push_back(stampOf(k));
    was_probe = probe_frame;
    if (frame.role == FrameRole::kCycle && frame.effective_setting) {
      // Exposed at a cycle setting between limits in force when it was commanded.
      double lo = 100.0, hi = 0.0;
      for (size_t j = k >= 10 ? k - 10 : 0; j < k; ++j) {
        lo = std::min(lo, r.plans[j].frame.limits.min);
        hi = std::max(hi, r.plans[j].frame.limits.max);
      }
      EXPECT_GE(*frame.effective_setting, lo - 1e-9) << "frame " << k;
      EXPECT_LE(*frame.effective_setting, hi + 1e-9) << "frame " << k;
      EXPECT_LT(frame.cycle_index, 5);
    }
  }
  // Probe frames: exposed at the probe's first command, issued at 0, 5, 10 s,
  // from a response delay later.
  ASSERT_EQ(probe_starts.size(), 4u);
  for (size_t i = 0; i < probe_starts.size(); ++i) {
    EXPECT_NEAR(probe_starts[i], 5.0 * i + 0.2, 1e-9);
  }
  // The fourth probe (15 s .. 16.9 s) has not finished in 16 s.
  EXPECT_EQ(r.results.size(), 3u);
}

TEST(ExposureScheduler, FramesLabelledZeroToFourAreAFullSetOnADelayedCamera) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  DelayedCamera camera(0.2);
  std::vector<std::pair<int, double>> cycle;  // (cycle index, true setting) of cycle frames
  std::vector<double> set_completed;          // stamps of completed full sets
  std::vector<double> set;
  for (int k = 0; k < 25 * 5; ++k) {
    const FramePlan plan = scheduler.onFrame(stampOf(k));
    if (plan.frame.sample_index >= 0) {
      scheduler.onValidCount(stampOf(k),
                             static_cast<uint32_t>(peakCurve(*plan.frame.commanded_setting)));
    }
    if (plan.command) camera.command(stampOf(k), *plan.command);
    const auto truth = camera.effectiveAt(stampOf(k));
    if (plan.frame.role != FrameRole::kCycle || !truth || stampOf(k) < 3.0) continue;
    ASSERT_TRUE(plan.frame.effective_setting);
    EXPECT_DOUBLE_EQ(*plan.frame.effective_setting, *truth);
    if (plan.frame.cycle_index == 0) set.clear();
    set.push_back(*truth);
    if (plan.frame.cycle_index == 4 && set.size() == 5) {
      std::sort(set.begin(), set.end());
      const auto expected =
          CyclePattern(CyclePatternType::kRampUpDown, 5).settings(plan.frame.limits);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(set[i], expected[i], 1e-9);
      set_completed.push_back(stampOf(k));
    }
  }
  // 3 s .. 5 s of cycling (the next probe starts at 5 s): 2 s at 5 full sets a second.
  ASSERT_GE(set_completed.size(), 9u);
  for (size_t i = 1; i < set_completed.size(); ++i) {
    EXPECT_NEAR(set_completed[i] - set_completed[i - 1], 0.2, 1e-9);
  }
}

TEST(ExposureScheduler, ProbeSamplesAreExposedAtTheirSettingOnADelayedCamera) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  DelayedCamera camera(0.2);
  int samples = 0;
  for (int k = 0; k < 250; ++k) {
    const FramePlan plan = scheduler.onFrame(stampOf(k));
    if (plan.frame.sample_index >= 0) {
      ++samples;
      ASSERT_TRUE(camera.effectiveAt(stampOf(k)));
      EXPECT_DOUBLE_EQ(*camera.effectiveAt(stampOf(k)), *plan.frame.commanded_setting);
      scheduler.onValidCount(stampOf(k), 1000);
    }
    if (plan.command) camera.command(stampOf(k), *plan.command);
  }
  EXPECT_EQ(samples, 16);
}

TEST(ExposureScheduler, MissingOrLateValidCountsKeepTheLimits) {
  SchedulerConfig config = paperConfig();
  config.sample_timeout_s = 0.5;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  // First probe answered: limits from the peak.
  ScheduledRun r = run(scheduler, 100, peakCurve);
  ASSERT_EQ(r.results.size(), 1u);
  const ExposureLimits first = scheduler.limits();
  // Second probe: N never arrives.
  r = run(scheduler, 150, {}, 100);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_FALSE(r.results[0].limits_updated);
  EXPECT_DOUBLE_EQ(scheduler.limits().min, first.min);
  EXPECT_DOUBLE_EQ(scheduler.limits().max, first.max);
  EXPECT_NE(r.results[0].status.find("8 of 8"), std::string::npos);
  // The result came sample_timeout after the last sample frame, not before.
  EXPECT_FALSE(scheduler.awaitingValidCount());
}

TEST(ExposureScheduler, AwaitsValidCountsOfProbeSamples) {
  ExposureScheduler scheduler(paperConfig(), kFramePeriod, kSpanDb);
  bool awaited = false;
  for (int k = 0; k < 20; ++k) {
    const FramePlan plan = scheduler.onFrame(stampOf(k));
    if (plan.frame.sample_index >= 0) {
      EXPECT_TRUE(scheduler.awaitingValidCount());
      EXPECT_TRUE(scheduler.awaitingValidCount(stampOf(k)));
      EXPECT_FALSE(scheduler.awaitingValidCount(stampOf(k - 1)));
      awaited = true;
      EXPECT_FALSE(scheduler.onValidCount(stampOf(k) + 0.5 * kFramePeriod, 10));
      EXPECT_TRUE(scheduler.onValidCount(stampOf(k), 10));
      EXPECT_FALSE(scheduler.awaitingValidCount());
    }
  }
  EXPECT_TRUE(awaited);
}

TEST(ExposureScheduler, FixedModeCommandsOnceAndSettles) {
  SchedulerConfig config = paperConfig();
  config.mode = ExposureMode::kFixed;
  config.fixed_setting = 42.0;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  const ScheduledRun r = run(scheduler, 20);
  ASSERT_TRUE(r.plans[0].command);
  EXPECT_DOUBLE_EQ(*r.plans[0].command, 42.0);
  for (size_t k = 1; k < r.plans.size(); ++k) EXPECT_FALSE(r.plans[k].command);
  // Commanded after frame 0, in force from frame 1, settled 0.2 s later.
  EXPECT_FALSE(r.plans[5].frame.settled);
  EXPECT_TRUE(r.plans[6].frame.settled);
  EXPECT_EQ(r.plans[6].frame.role, FrameRole::kFixed);
  config.fixed_setting = 60.0;
  scheduler.configure(config);
  EXPECT_DOUBLE_EQ(*scheduler.onFrame(stampOf(20)).command, 60.0);
}

TEST(ExposureScheduler, SweepStepsThroughTheSettingsWithSettling) {
  SchedulerConfig config = paperConfig();
  config.mode = ExposureMode::kSweep;
  config.sweep_settings = 6;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  const ScheduledRun r = run(scheduler, 200);
  std::vector<double> sampled;
  for (const auto& plan : r.plans) {
    if (plan.frame.sample_index >= 0) {
      EXPECT_TRUE(plan.frame.settled);
      EXPECT_EQ(plan.frame.role, FrameRole::kSweep);
      sampled.push_back(*plan.frame.commanded_setting);
    }
  }
  ASSERT_GE(sampled.size(), 12u);
  for (size_t i = 0; i < sampled.size(); ++i) EXPECT_DOUBLE_EQ(sampled[i], 20.0 * (i % 6));
  EXPECT_TRUE(r.results.empty());
}

TEST(ExposureScheduler, GreyWorldAutoConvergesToEighteenPercent) {
  SchedulerConfig config = paperConfig();
  config.mode = ExposureMode::kAuto;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  DelayedCamera camera(0.2);
  // A scene whose mean is 18% at E = 63.2: mean = 0.18 * exposure ratio.
  const auto mean_at = [](double e) {
    return std::min(1.0, 0.18 * std::pow(10.0, (e - 63.2) / 100.0 * kSpanDb / 20.0));
  };
  double mean = 0.0;
  for (int k = 0; k < 250; ++k) {
    const auto effective = camera.effectiveAt(stampOf(k));
    mean = effective ? mean_at(*effective) : 0.5;
    const FramePlan plan = scheduler.onFrame(stampOf(k), mean);
    if (plan.command) camera.command(stampOf(k), *plan.command);
  }
  EXPECT_NEAR(mean, 0.18, 0.01);
}

TEST(ExposureScheduler, RejectsBadConfigNamingTheField) {
  SchedulerConfig config = paperConfig();
  config.threshold_fraction = 1.5;
  EXPECT_NE(validate(config).find("threshold_fraction"), std::string::npos);
  EXPECT_THROW(ExposureScheduler(config, kFramePeriod, kSpanDb), std::invalid_argument);
  EXPECT_EQ(validate(SchedulerConfig{}), "");
  for (auto mode :
       {ExposureMode::kBracket, ExposureMode::kAuto, ExposureMode::kFixed, ExposureMode::kSweep}) {
    EXPECT_EQ(parseExposureMode(exposureModeName(mode)), mode);
  }
}

// ---- limits: adaptive and full ----

SchedulerConfig adaptiveConfig() {
  SchedulerConfig config;
  config.limits = LimitsMode::kAdaptive;
  config.min_valid_count = 10;  // the test scene has 100 pixels
  return config;
}

struct AdaptiveRun {
  std::vector<FramePlan> plans;
  std::vector<std::optional<double>> truth;  // setting each frame was really exposed at
  std::vector<ProbeResult> results;
  std::vector<double> result_stamps;
};

// Frames through a camera with a 0.2 s delay; each frame's mask (from its true
// setting, `shift(t)`) goes back at once, as the experiments' rig does.
AdaptiveRun runAdaptive(ExposureScheduler& scheduler, int frames,
                        const std::function<double(double)>& shift = {}) {
  AdaptiveRun out;
  DelayedCamera camera(0.2);
  for (int k = 0; k < frames; ++k) {
    const double t = stampOf(k);
    const FramePlan plan = scheduler.onFrame(t);
    const auto truth = camera.effectiveAt(t);
    if (truth) {
      const stereo::ValidMask mask = sceneMask(*truth, shift ? shift(t) : 0.0);
      scheduler.onValidity(t, mask.count(), &mask);
    }
    if (plan.command) camera.command(t, *plan.command);
    if (auto result = scheduler.takeProbeResult()) {
      out.results.push_back(*result);
      out.result_stamps.push_back(t);
    }
    out.plans.push_back(plan);
    out.truth.push_back(truth);
  }
  return out;
}

TEST(ExposureSchedulerAdaptive, ProbesOneSettingAFrameLabelledByTheResponseDelay) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  const AdaptiveRun r = runAdaptive(scheduler, 50);
  // The first probe's 9th frame is a second one at the middle setting (the
  // re-draw rate's pair; no probe before it says where the scene is seen).
  std::vector<double> probe = probeSettings(8);
  probe.push_back(probe[4]);
  std::vector<int> sample_frames;
  for (size_t k = 0; k < r.plans.size(); ++k) {
    const FrameLabel& label = r.plans[k].frame;
    if (label.sample_index < 0) continue;
    sample_frames.push_back(static_cast<int>(k));
    ASSERT_TRUE(r.truth[k]);
    EXPECT_DOUBLE_EQ(*r.truth[k], probe[label.sample_index]) << "frame " << k;
    EXPECT_DOUBLE_EQ(*label.effective_setting, *r.truth[k]);
    EXPECT_EQ(label.role, FrameRole::kProbe);
    EXPECT_EQ(label.merge.kind, stereo::MergeTag::Kind::kSet);
    EXPECT_EQ(label.merge.index, label.sample_index);
    EXPECT_EQ(label.merge.size, 9);
  }
  // Nine consecutive frames, the first a response delay (5 frames) after the first command.
  ASSERT_EQ(sample_frames.size(), 9u);
  EXPECT_EQ(sample_frames.front(), 5);
  EXPECT_EQ(sample_frames.back(), 13);
  // Every frame the camera took at a commanded setting is merged: no dead frames.
  for (size_t k = 0; k < r.plans.size(); ++k) {
    if (r.truth[k]) {
      EXPECT_NE(r.plans[k].frame.merge.kind, stereo::MergeTag::Kind::kNone) << k;
    }
  }
}

TEST(ExposureSchedulerAdaptive, ChoosesSettingsWhoseUnionCoversBothHalves) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  const AdaptiveRun r = runAdaptive(scheduler, 60);
  ASSERT_GE(r.results.size(), 1u);
  const ProbeResult& first = r.results.front();
  EXPECT_TRUE(first.limits_updated) << first.status;

  EXPECT_EQ(first.covered_count, 100u);
  ASSERT_EQ(first.cycle_settings.size(), 5u);
  EXPECT_EQ(scheduler.cycleSettings(), first.cycle_settings);
  // The cycle's frames after the choice really are at the chosen settings, a
  // full set each 5, but for the exploring slot: it takes its own setting, then
  // each setting between neighbouring chosen ones a probe spacing apart (the
  // midpoints the 8-setting probe did not measure), a set each, in turn.
  const std::vector<double> midpoints = {0.5 * (first.cycle_settings[0] + first.cycle_settings[1]),
                                         0.5 * (first.cycle_settings[1] + first.cycle_settings[2]),
                                         0.5 * (first.cycle_settings[3] + first.cycle_settings[4])};
  ASSERT_EQ(first.explored.size(), midpoints.size()) << first.status;
  for (size_t i = 0; i < midpoints.size(); ++i) EXPECT_DOUBLE_EQ(first.explored[i], midpoints[i]);
  std::set<double> seen;
  std::vector<std::vector<double>> sets;
  for (size_t k = 40; k < r.plans.size(); ++k) {
    const FrameLabel& label = r.plans[k].frame;
    if (label.role != FrameRole::kCycle) continue;
    EXPECT_EQ(label.merge.kind, stereo::MergeTag::Kind::kSet);
    seen.insert(*r.truth[k]);
    if (label.merge.index == 0 || sets.empty()) sets.emplace_back();
    sets.back().push_back(*r.truth[k]);
  }
  std::set<double> expected(first.cycle_settings.begin(), first.cycle_settings.end());
  expected.insert(midpoints.begin(), midpoints.end());
  EXPECT_EQ(seen, expected);
  int explored_sets = 0;
  for (size_t i = 1; i + 1 < sets.size(); ++i) {  // whole sets
    std::vector<double> set = sets[i];
    std::sort(set.begin(), set.end());
    ASSERT_EQ(set.size(), 5u);
    std::vector<double> others;  // what is not the chosen settings but the exploring one
    std::set_difference(set.begin(), set.end(), first.cycle_settings.begin(),
                        first.cycle_settings.end(), std::back_inserter(others));
    EXPECT_LE(others.size(), 1u) << "set " << i;
    explored_sets += static_cast<int>(others.size());
  }
  EXPECT_GE(explored_sets, 3);
  stereo::ValidMask covered = sceneMask(first.cycle_settings[0]);
  for (double e : first.cycle_settings) stereo::unite(&covered, sceneMask(e));
  EXPECT_EQ(covered.count(), 100u);
}

TEST(ExposureSchedulerAdaptive, ProbesAgainWhenACycleSettingsCountDrops) {
  // The lit half's best setting moves from 20 to 60 at 2.02 s (off any probe grid).
  auto lamp = [](double t) { return t >= 2.02 ? 40.0 : 0.0; };
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  const AdaptiveRun r = runAdaptive(scheduler, 25 * 4, lamp);
  ASSERT_GE(r.results.size(), 2u);
  EXPECT_EQ(scheduler.reprobesOnDrop(), 1);
  // The second probe finished within a second of the change, not at the 5 s period.
  EXPECT_GT(r.result_stamps[1], 2.02);
  EXPECT_LT(r.result_stamps[1], 3.02);
  stereo::ValidMask covered = sceneMask(r.results[1].cycle_settings[0], 40.0);
  for (double e : r.results[1].cycle_settings) stereo::unite(&covered, sceneMask(e, 40.0));
  EXPECT_EQ(covered.count(), 100u);
  // The set in flight while the probe's last frames arrive (a response delay)
  // was commanded over the full range, not at the settings that lost the scene.
  size_t k_done = 0;
  while (k_done < r.plans.size() && std::abs(stampOf(k_done) - r.result_stamps[1]) > 1e-9) ++k_done;
  ASSERT_LE(k_done + 6, r.truth.size());
  std::set<double> in_flight;
  for (size_t k = k_done + 1; k <= k_done + 5; ++k) {
    EXPECT_EQ(r.plans[k].frame.role, FrameRole::kCycle) << k;
    in_flight.insert(*r.truth[k]);
  }
  EXPECT_EQ(std::vector<double>(in_flight.begin(), in_flight.end()),
            (std::vector<double>{0, 25, 50, 75, 100}));

  SchedulerConfig period_only = adaptiveConfig();
  period_only.reprobe_drop = 0.0;
  ExposureScheduler patient(period_only, kFramePeriod, kSpanDb);
  const AdaptiveRun q = runAdaptive(patient, 25 * 4, lamp);
  EXPECT_EQ(q.results.size(), 1u);
  EXPECT_EQ(patient.reprobesOnDrop(), 0);
}

// A consecutive probe takes one frame more, for the re-draw rate: the first
// at the middle setting, the later ones at the setting that matched most at
// the probe before (the choice's first pick, CoverageChoice::covering[0]).
TEST(ExposureSchedulerAdaptive, ProbesTakeASecondFrameWhereTheLastProbeMatchedMost) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  const AdaptiveRun r = runAdaptive(scheduler, 25 * 6);  // probes at 0 s and 5 s
  ASSERT_GE(r.results.size(), 2u);
  ASSERT_EQ(r.results[0].samples.size(), 9u);
  EXPECT_DOUBLE_EQ(r.results[0].samples[8].setting, probeSettings(8)[4]);
  ASSERT_EQ(r.results[1].samples.size(), 9u);
  // The first probe's most (14.3, 28.6, 71.4 and 85.7 each see one half,
  // 50 pixels): the first of equals, 14.3.
  uint32_t most = 0;
  double most_setting = -1.0;
  for (const auto& sample : r.results[0].samples) {
    ASSERT_TRUE(sample.valid_count);
    if (*sample.valid_count > most) {
      most = *sample.valid_count;
      most_setting = sample.setting;
    }
  }
  EXPECT_DOUBLE_EQ(most_setting, probeSettings(8)[1]);
  EXPECT_DOUBLE_EQ(r.results[1].samples[8].setting, most_setting);
  // Its frame is a probe frame exposed there, merged with the probe's set of 9.
  int nine = 0;
  for (size_t k = 0; k < r.plans.size(); ++k) {
    const FrameLabel& label = r.plans[k].frame;
    if (label.sample_index != 8 || stampOf(k) <= r.result_stamps[0]) continue;
    ++nine;
    EXPECT_DOUBLE_EQ(*r.truth[k], most_setting);
    EXPECT_EQ(label.merge.size, 9);
  }
  EXPECT_EQ(nine, 1);
}

TEST(ExposureSchedulerAdaptive, MissingMasksKeepTheSettings) {
  ExposureScheduler scheduler(adaptiveConfig(), kFramePeriod, kSpanDb);
  int results = 0;
  for (int k = 0; k < 80; ++k) {
    const FramePlan plan = scheduler.onFrame(stampOf(k));
    if (plan.frame.sample_index >= 0) scheduler.onValidCount(stampOf(k), 50);  // no mask
    if (auto result = scheduler.takeProbeResult()) {
      ++results;
      EXPECT_FALSE(result->limits_updated);
      EXPECT_NE(result->status.find("valid mask missing"), std::string::npos) << result->status;
    }
  }
  EXPECT_EQ(results, 1);
  EXPECT_TRUE(scheduler.cycleSettings().empty());
}

TEST(ExposureSchedulerAdaptive, WithTheDelayNotKnownTheProbeSettles) {
  SchedulerConfig config = adaptiveConfig();
  config.response_delay_known = false;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  const AdaptiveRun r = runAdaptive(scheduler, 100);
  int samples = 0;
  for (const auto& plan : r.plans) {
    if (plan.frame.sample_index < 0) continue;
    ++samples;
    EXPECT_TRUE(plan.frame.settled);
    EXPECT_EQ(plan.frame.merge.kind, stereo::MergeTag::Kind::kGroup);
  }
  EXPECT_EQ(samples, 8);
  ASSERT_EQ(r.results.size(), 1u);
  EXPECT_TRUE(r.results[0].limits_updated) << r.results[0].status;
}

// A delay measured while a probe settles (dc1394: measured on opening) cuts
// that probe short; the next frame starts it again on consecutive frames, not
// a probe period later.
TEST(ExposureSchedulerAdaptive, AProbeCutShortByAMeasuredDelayRunsAgainAtOnce) {
  SchedulerConfig config = adaptiveConfig();
  config.response_delay_known = false;
  ExposureScheduler scheduler(config, kFramePeriod, kSpanDb);
  int k = 0;
  for (; k < 20; ++k) scheduler.onFrame(stampOf(k));
  ASSERT_TRUE(scheduler.probing());
  config.response_delay_known = true;
  config.response_delay_s = 3 * kFramePeriod;
  scheduler.configure(config);
  EXPECT_FALSE(scheduler.probing());
  const std::vector<double> probe = probeSettings(8);
  std::vector<double> commands;
  for (int i = 0; i < 8; ++i, ++k) {
    const FramePlan plan = scheduler.onFrame(stampOf(k));
    ASSERT_TRUE(plan.command) << "frame " << k;
    commands.push_back(*plan.command);
  }
  EXPECT_EQ(commands, probe);  // one setting a frame, from the first
}

TEST(ExposureSchedulerLimits, FullRangeNeverProbesAndPaperProbeFramesAreNotMerged) {
  SchedulerConfig full;
  full.limits = LimitsMode::kFull;
  ExposureScheduler bracket(full, kFramePeriod, kSpanDb);
  std::set<double> settings;
  for (int k = 0; k < 25 * 6; ++k) {
    const FramePlan plan = bracket.onFrame(stampOf(k));
    EXPECT_NE(plan.frame.role, FrameRole::kProbe);
    if (plan.command) settings.insert(*plan.command);
  }
  EXPECT_EQ(std::vector<double>(settings.begin(), settings.end()),
            (std::vector<double>{0, 25, 50, 75, 100}));
  EXPECT_FALSE(bracket.takeProbeResult());

  ExposureScheduler paper(paperConfig(), kFramePeriod, kSpanDb);
  const ScheduledRun r = run(paper, 100, peakCurve);
  int probe_frames = 0;
  for (const auto& plan : r.plans) {
    if (plan.frame.role == FrameRole::kProbe) {
      ++probe_frames;
      EXPECT_EQ(plan.frame.merge.kind, stereo::MergeTag::Kind::kNone);
    } else if (plan.frame.role == FrameRole::kCycle && plan.frame.effective_setting) {
      EXPECT_EQ(plan.frame.merge.kind, stereo::MergeTag::Kind::kSet);
      EXPECT_EQ(plan.frame.merge.size, 5);
    }
  }
  EXPECT_GT(probe_frames, 40);  // 8 x (settle + a frame)
}

}  // namespace
}  // namespace hdr_stereo::exposure
