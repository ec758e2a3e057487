#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "hdr_stereo/exposure/limit_prober.h"

namespace hdr_stereo::exposure {
namespace {

std::vector<ProbeSample> sample(const std::function<double(double)>& n_of_setting) {
  std::vector<ProbeSample> samples;
  for (double s : probeSettings(8)) {
    samples.push_back({s, static_cast<uint32_t>(std::lround(n_of_setting(s)))});
  }
  return samples;
}

TEST(LimitProber, EightSettingsOverTheFullRange) {
  const auto settings = probeSettings(8);
  ASSERT_EQ(settings.size(), 8u);
  EXPECT_DOUBLE_EQ(settings.front(), 0.0);
  EXPECT_DOUBLE_EQ(settings.back(), 100.0);
  for (size_t i = 1; i < settings.size(); ++i)
    EXPECT_NEAR(settings[i] - settings[i - 1], 100.0 / 7, 1e-9);
}

TEST(LimitProber, SinglePeakGivesTheThresholdCrossingsRefinedBetweenProbePoints) {
  // N(E) = 50000 exp(-(E - 40)^2 / (2 15^2)); it is at 25% of the peak at
  // E = 40 -+ 15 sqrt(2 ln 4) = 15.02 and 64.98.
  const auto curve = [](double e) { return 50000.0 * std::exp(-(e - 40) * (e - 40) / 450.0); };
  const auto samples = sample(curve);
  const ProbeResult result = evaluateProbe(samples, 0.25, 200, {0.0, 100.0});
  EXPECT_TRUE(result.limits_updated);
  EXPECT_FALSE(result.fell_back_to_full_range);
  uint32_t best = 0;
  for (const auto& s : samples) best = std::max(best, *s.valid_count);
  EXPECT_EQ(result.threshold_count, static_cast<uint32_t>(std::ceil(0.25 * best)));
  const double spacing = 100.0 / 7;
  const double true_min = 40 - 15 * std::sqrt(2 * std::log(4.0));
  const double true_max = 40 + 15 * std::sqrt(2 * std::log(4.0));
  // Between probe points, not on them: the setting 14.3 has N = 11.6% of the
  // peak (below), 28.6 has 75% (above).
  EXPECT_GT(result.limits.min, spacing);
  EXPECT_LT(result.limits.min, 2 * spacing);
  EXPECT_GT(result.limits.max, 4 * spacing);
  EXPECT_LT(result.limits.max, 5 * spacing);
  EXPECT_NEAR(result.limits.min, true_min, 4.0);
  EXPECT_NEAR(result.limits.max, true_max, 4.0);
  EXPECT_NE(result.status.find("limits"), std::string::npos);
}

TEST(LimitProber, PlateauReachesOutToWhereItFalls) {
  // Good everywhere from E = 20 to 80, nothing outside.
  const auto curve = [](double e) { return e >= 20 && e <= 80 ? 40000.0 : 0.0; };
  const ProbeResult result = evaluateProbe(sample(curve), 0.25, 200, {0.0, 100.0});
  const double spacing = 100.0 / 7;
  // Linear between 14.3 (N 0) and 28.6 (N 40000): 10000 is reached 1/4 of the way out.
  EXPECT_NEAR(result.limits.min, 2 * spacing - 0.75 * spacing, 1e-9);
  EXPECT_NEAR(result.limits.max, 5 * spacing + 0.75 * spacing, 1e-9);
  EXPECT_TRUE(result.limits_updated);
}

TEST(LimitProber, MonotoneCurveReachesTheEndOfTheRange) {
  // A dark scene: more exposure is always better.
  const auto curve = [](double e) { return 300.0 * e; };
  const ProbeResult result = evaluateProbe(sample(curve), 0.25, 200, {0.0, 100.0});
  EXPECT_DOUBLE_EQ(result.limits.max, 100.0);
  EXPECT_GT(result.limits.min, 100.0 / 7);  // 25% of 30000 is reached at E = 25
  EXPECT_LT(result.limits.min, 2 * 100.0 / 7);
}

TEST(LimitProber, AllBelowThresholdFallsBackToTheFullRange) {
  const auto curve = [](double e) { return e > 50 ? 120.0 : 30.0; };  // all under the 200 floor
  const ProbeResult result = evaluateProbe(sample(curve), 0.25, 200, {30.0, 70.0});
  EXPECT_TRUE(result.fell_back_to_full_range);
  EXPECT_TRUE(result.limits_updated);
  EXPECT_DOUBLE_EQ(result.limits.min, 0.0);
  EXPECT_DOUBLE_EQ(result.limits.max, 100.0);
  EXPECT_EQ(result.threshold_count, 200u);
  const ProbeResult black =
      evaluateProbe(sample([](double) { return 0.0; }), 0.25, 0, {30.0, 70.0});
  EXPECT_TRUE(black.fell_back_to_full_range);
  EXPECT_DOUBLE_EQ(black.limits.max, 100.0);
}

TEST(LimitProber, MissingSamplesKeepThePreviousLimitsAndSaySo) {
  auto samples = sample([](double e) { return 50000.0 * std::exp(-(e - 40) * (e - 40) / 450.0); });
  samples[3].valid_count.reset();
  samples[6].valid_count.reset();
  const ProbeResult result = evaluateProbe(samples, 0.25, 200, {30.0, 70.0});
  EXPECT_FALSE(result.limits_updated);
  EXPECT_FALSE(result.fell_back_to_full_range);
  EXPECT_DOUBLE_EQ(result.limits.min, 30.0);
  EXPECT_DOUBLE_EQ(result.limits.max, 70.0);
  EXPECT_NE(result.status.find("2 of 8"), std::string::npos) << result.status;
  EXPECT_NE(result.status.find("kept"), std::string::npos) << result.status;
  ASSERT_EQ(result.samples.size(), 8u);
  EXPECT_FALSE(result.samples[3].valid_count);
}

TEST(LimitProber, HigherThresholdNarrowsTheLimits) {
  const auto samples =
      sample([](double e) { return 50000.0 * std::exp(-(e - 40) * (e - 40) / 450.0); });
  const ProbeResult loose = evaluateProbe(samples, 0.1, 0, {});
  const ProbeResult tight = evaluateProbe(samples, 0.6, 0, {});
  EXPECT_LT(loose.limits.min, tight.limits.min);
  EXPECT_GT(loose.limits.max, tight.limits.max);
  EXPECT_LT(tight.limits.min, tight.limits.max);
}

}  // namespace
}  // namespace hdr_stereo::exposure
