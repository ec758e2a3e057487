#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "hdr_stereo/exposure/exposure_scheduler.h"

namespace hdr_stereo {
namespace exposure {
namespace {

constexpr double kFramePeriod = 0.04;  // 25 Hz
constexpr double kSpanDb = 78.0;

// A camera that applies a command from the first frame at least its response
// delay after the frame it was issued after, as SimStereoCamera does.
class DelayedCamera {
 public:
  explicit DelayedCamera(double delay_s) : delay_s_(delay_s) {}
  void command(double issued_after_stamp, double setting) {
    commands_[issued_after_stamp + delay_s_] = setting;
  }
  std::optional<double> effectiveAt(double stamp) const {
    std::optional<double> value;
    for (const auto& [from, setting] : commands_) {
      if (from <= stamp + 1e-9) value = setting;
    }
    return value;
  }

 private:
  double delay_s_;
  std::map<double, double> commands_;
};

double stampOf(int k) {
  return k * kFramePeriod;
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  SchedulerConfig config;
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
  ExposureScheduler scheduler(SchedulerConfig{}, kFramePeriod, kSpanDb);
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
  SchedulerConfig config;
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
  SchedulerConfig config;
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
  SchedulerConfig config;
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
  SchedulerConfig config;
  config.threshold_fraction = 1.5;
  EXPECT_NE(validate(config).find("threshold_fraction"), std::string::npos);
  EXPECT_THROW(ExposureScheduler(config, kFramePeriod, kSpanDb), std::invalid_argument);
  EXPECT_EQ(validate(SchedulerConfig{}), "");
  for (auto mode :
       {ExposureMode::kBracket, ExposureMode::kAuto, ExposureMode::kFixed, ExposureMode::kSweep}) {
    EXPECT_EQ(parseExposureMode(exposureModeName(mode)), mode);
  }
}

}  // namespace
}  // namespace exposure
}  // namespace hdr_stereo
