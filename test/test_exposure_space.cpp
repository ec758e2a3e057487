#include <gtest/gtest.h>

#include <cmath>

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {
namespace {

// An MT9V022-like camera: the shutter could integrate longer than a 25 Hz frame.
camera::ExposureRange referenceRange() {
  camera::ExposureRange range;
  range.shutter_min_s = 20e-6;
  range.shutter_max_s = 0.1;
  range.gain_min_db = 0.0;
  range.gain_max_db = 12.0;
  range.shutter_raw_min = 1;
  range.shutter_raw_max = 5000;
  range.gain_raw_min = 16;
  range.gain_raw_max = 64;
  return range;
}

double logExposure(const camera::Exposure& e) {
  return std::log(e.shutter_s) + e.gain_db * std::log(10.0) / 20.0;
}

TEST(ExposureSpace, EndsAreTheExtremesAndShutterStopsAtTheFramePeriod) {
  const ExposureSpace space(referenceRange(), 0.04);
  EXPECT_DOUBLE_EQ(space.shutterMax(), 0.04);
  const auto low = space.toExposure(0.0);
  EXPECT_DOUBLE_EQ(low.shutter_s, 20e-6);
  EXPECT_DOUBLE_EQ(low.gain_db, 0.0);
  const auto high = space.toExposure(100.0);
  EXPECT_NEAR(high.shutter_s, 0.04, 1e-12);
  EXPECT_NEAR(high.gain_db, 12.0, 1e-9);
  // 20 us .. 40 ms is 66 dB, plus 12 dB of gain.
  EXPECT_NEAR(space.spanDb(), 20.0 * std::log10(0.04 / 20e-6) + 12.0, 1e-9);
}

TEST(ExposureSpace, SettingRoundTripsThroughAbsoluteUnits) {
  const ExposureSpace space(referenceRange(), 0.04);
  for (double e = 0.0; e <= 100.0; e += 0.25) {
    EXPECT_NEAR(space.toSetting(space.toExposure(e)), e, 1e-9) << "E = " << e;
  }
}

TEST(ExposureSpace, ShutterFirstThenGainMonotonicAndLinearInLogExposure) {
  const ExposureSpace space(referenceRange(), 0.04);
  const double step = 0.5;
  double previous_log = -1e9;
  camera::Exposure previous = space.toExposure(0.0);
  const double log_step = (logExposure(space.toExposure(100.0)) - logExposure(previous)) / 200.0;
  for (double e = step; e <= 100.0 + 1e-9; e += step) {
    const auto exposure = space.toExposure(e);
    EXPECT_GE(exposure.shutter_s, previous.shutter_s);
    EXPECT_GE(exposure.gain_db, previous.gain_db);
    // Gain only rises once the shutter is at its maximum.
    if (exposure.gain_db > 1e-9) {
      EXPECT_NEAR(exposure.shutter_s, 0.04, 1e-12) << "E = " << e;
    }
    EXPECT_LE(exposure.shutter_s, 0.04 + 1e-15);
    const double log_e = logExposure(exposure);
    EXPECT_GT(log_e, previous_log);
    EXPECT_NEAR(log_e - logExposure(previous), log_step, 1e-9) << "E = " << e;
    previous_log = log_e;
    previous = exposure;
  }
}

TEST(ExposureSpace, ClampsOutOfRangeInput) {
  const ExposureSpace space(referenceRange(), 0.04);
  EXPECT_DOUBLE_EQ(space.toSetting({1.0, 40.0}), 100.0);
  EXPECT_DOUBLE_EQ(space.toSetting({1e-9, -5.0}), 0.0);
  EXPECT_DOUBLE_EQ(space.toExposure(-3.0).shutter_s, space.toExposure(0.0).shutter_s);
  EXPECT_DOUBLE_EQ(space.toExposure(NAN).shutter_s, space.toExposure(0.0).shutter_s);
}

TEST(ExposureSpace, RawRegistersRoundTripAndAreMonotonic) {
  const auto range = referenceRange();
  const ExposureSpace space(range, 0.04);
  for (uint32_t s = range.shutter_raw_min; s <= range.shutter_raw_max; s += 7) {
    for (uint32_t g = range.gain_raw_min; g <= range.gain_raw_max; g += 3) {
      const RawExposure raw{s, g};
      const RawExposure back = space.toRaw(space.fromRaw(raw));
      EXPECT_EQ(back.shutter, s);
      EXPECT_EQ(back.gain, g);
    }
  }
  RawExposure previous = space.toRaw(space.toExposure(0.0));
  EXPECT_EQ(previous.shutter, range.shutter_raw_min);
  EXPECT_EQ(previous.gain, range.gain_raw_min);
  for (double e = 1.0; e <= 100.0; e += 1.0) {
    const RawExposure raw = space.toRaw(space.toExposure(e));
    EXPECT_GE(raw.shutter, previous.shutter);
    EXPECT_GE(raw.gain, previous.gain);
    previous = raw;
  }
  EXPECT_EQ(previous.gain, range.gain_raw_max);
  // 40 ms of a 20 us .. 100 ms register span.
  EXPECT_NEAR(previous.shutter, 1 + (0.04 - 20e-6) / (0.1 - 20e-6) * 4999, 1.0);
}

TEST(ExposureSpace, SettingFromRawRegisters) {
  const ExposureSpace space(referenceRange(), 0.04);
  // A linear shutter register is coarse at short shutters (one 20 us step
  // doubles a 20 us exposure) and fine at long ones.
  for (double e = 50.0; e <= 100.0; e += 5.0) {
    const double back = space.toSetting(space.fromRaw(space.toRaw(space.toExposure(e))));
    EXPECT_NEAR(back, e, 0.25) << "E = " << e;
  }
  double previous = -1.0;
  for (uint32_t s = 1; s <= 5000; s += 50) {
    const double e = space.toSetting(space.fromRaw({s, 16}));
    EXPECT_GE(e, previous);
    previous = e;
  }
}

TEST(ExposureSpace, RejectsInconsistentRangesNamingTheField) {
  auto range = referenceRange();
  range.shutter_min_s = 0.0;
  try {
    ExposureSpace space(range, 0.04);
    FAIL() << "accepted a zero shutter";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("shutter_min_s"), std::string::npos);
  }
  range = referenceRange();
  range.gain_max_db = -1.0;
  EXPECT_THROW(ExposureSpace(range, 0.04), std::invalid_argument);
  EXPECT_THROW(ExposureSpace(referenceRange(), 0.0), std::invalid_argument);
  EXPECT_THROW(ExposureSpace(referenceRange(), 1e-6), std::invalid_argument);
}

TEST(ExposureSpace, ShutterOnlyCamera) {
  auto range = referenceRange();
  range.gain_max_db = range.gain_min_db;
  range.gain_raw_max = range.gain_raw_min;
  const ExposureSpace space(range, 0.04);
  EXPECT_NEAR(space.toExposure(100.0).shutter_s, 0.04, 1e-12);
  EXPECT_EQ(space.toRaw(space.toExposure(50.0)).gain, range.gain_raw_min);
  EXPECT_NEAR(space.toSetting(space.toExposure(37.0)), 37.0, 1e-9);
}

}  // namespace
}  // namespace hdr_stereo::exposure
