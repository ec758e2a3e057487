#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hdr_stereo/exposure/cycle_pattern.h"

namespace hdr_stereo::exposure {
namespace {

std::vector<int> indices(const CyclePattern& pattern, int steps) {
  std::vector<int> out;
  for (int k = 0; k < steps; ++k) out.push_back(pattern.index(k));
  return out;
}

TEST(CyclePattern, RampUpRampDownForFiveExposures) {
  const CyclePattern pattern(CyclePatternType::kRampUpDown, 5);
  EXPECT_EQ(pattern.period(), 10);
  EXPECT_EQ(indices(pattern, 20),
            (std::vector<int>{0, 1, 2, 3, 4, 4, 3, 2, 1, 0, 0, 1, 2, 3, 4, 4, 3, 2, 1, 0}));
  // No step larger than one setting spacing, and every half period a full set.
  for (int k = 1; k < 40; ++k) EXPECT_LE(std::abs(pattern.index(k) - pattern.index(k - 1)), 1);
  for (int start = 0; start < 40; start += 5) {
    std::set<int> set;
    for (int k = start; k < start + 5; ++k) set.insert(pattern.index(k));
    EXPECT_EQ(set.size(), 5u) << "half period starting at " << start;
  }
}

TEST(CyclePattern, SawToothForFiveExposures) {
  const CyclePattern pattern(CyclePatternType::kSawTooth, 5);
  EXPECT_EQ(pattern.period(), 5);
  EXPECT_EQ(indices(pattern, 12), (std::vector<int>{0, 1, 2, 3, 4, 0, 1, 2, 3, 4, 0, 1}));
}

TEST(CyclePattern, SettingsEvenlySpreadBetweenTheLimits) {
  const CyclePattern pattern(CyclePatternType::kRampUpDown, 5);
  const auto settings = pattern.settings({20.0, 60.0});
  ASSERT_EQ(settings.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(settings[i], 20.0 + 10.0 * i);
  EXPECT_EQ(CyclePattern(CyclePatternType::kSawTooth, 5).settings({20.0, 60.0}), settings);
}

TEST(CyclePattern, SineForFiveExposuresBunchesAtTheLimits) {
  const CyclePattern pattern(CyclePatternType::kSine, 5);
  EXPECT_EQ(pattern.period(), 10);
  const auto settings = pattern.settings({0.0, 100.0});
  const std::vector<double> expected{0.0, 50.0 * (1.0 - std::sqrt(0.5)), 50.0,
                                     50.0 * (1.0 + std::sqrt(0.5)), 100.0};
  ASSERT_EQ(settings.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(settings[i], expected[i], 1e-9);
  // A sampled sine: E(k) = 50 (1 - cos(pi k / 4)) over the first half period.
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(pattern.setting(pattern.index(k), {0.0, 100.0}),
                50.0 * (1.0 - std::cos(M_PI * k / 4.0)), 1e-9);
  }
  EXPECT_EQ(indices(pattern, 10), (std::vector<int>{0, 1, 2, 3, 4, 4, 3, 2, 1, 0}));
}

TEST(CyclePattern, OneExposureIsTheMiddleAndNamesParse) {
  const CyclePattern pattern(CyclePatternType::kRampUpDown, 1);
  EXPECT_DOUBLE_EQ(pattern.setting(pattern.index(7), {20.0, 60.0}), 40.0);
  EXPECT_THROW(CyclePattern(CyclePatternType::kSawTooth, 0), std::invalid_argument);
  for (auto type :
       {CyclePatternType::kRampUpDown, CyclePatternType::kSawTooth, CyclePatternType::kSine}) {
    EXPECT_EQ(parseCyclePattern(cyclePatternName(type)), type);
  }
  EXPECT_FALSE(parseCyclePattern("zigzag"));
}

}  // namespace
}  // namespace hdr_stereo::exposure
