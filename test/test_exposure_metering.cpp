#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "hdr_stereo/exposure/metering.h"

namespace hdr_stereo::exposure {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;

// A frame at `outside`, `inside` in the central ellipse metering weighs
// (semi-axes a quarter of the width and height), written out here on its own.
std::vector<uint8_t> centreFrame(uint8_t inside, uint8_t outside, int* inside_pixels) {
  std::vector<uint8_t> frame(kWidth * kHeight, outside);
  *inside_pixels = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double u = (x - 0.5 * (kWidth - 1)) / (0.25 * kWidth);
      const double v = (y - 0.5 * (kHeight - 1)) / (0.25 * kHeight);
      if (u * u + v * v <= 1.0) {
        frame[y * kWidth + x] = inside;
        ++*inside_pixels;
      }
    }
  }
  return frame;
}

TEST(Metering, UniformFrameMetersItsLevelEitherWay) {
  const std::vector<uint8_t> frame(kWidth * kHeight, 51);
  for (auto metering : {Metering::kAverage, Metering::kCentreWeighted}) {
    EXPECT_NEAR(meteredLevel(frame.data(), kWidth, kHeight, kWidth, metering), 0.2, 1e-12);
  }
}

TEST(Metering, CentreWeightedCountsTheCentreThreeQuarters) {
  int inside = 0;
  const std::vector<uint8_t> frame = centreFrame(255, 0, &inside);
  const double share = static_cast<double>(inside) / (kWidth * kHeight);
  EXPECT_NEAR(share, M_PI / 16.0, 0.01);  // a fifth of the frame
  const double average = meteredLevel(frame.data(), kWidth, kHeight, kWidth, Metering::kAverage);
  EXPECT_NEAR(average, share, 1e-12);
  const double centre =
      meteredLevel(frame.data(), kWidth, kHeight, kWidth, Metering::kCentreWeighted);
  EXPECT_NEAR(centre, kCentreWeight + (1.0 - kCentreWeight) * share, 1e-12);
  // A bright surround around a dark centre (a doorway seen from the yard, inverted): lower.
  const std::vector<uint8_t> inverted = centreFrame(0, 255, &inside);
  EXPECT_NEAR(meteredLevel(inverted.data(), kWidth, kHeight, kWidth, Metering::kCentreWeighted),
              (1.0 - kCentreWeight) * (1.0 - share), 1e-12);
}

TEST(Metering, RowStepIsHonouredAndEmptyFramesMeterZero) {
  // Padding bytes at 255 past each row's width must not count.
  const int step = kWidth + 16;
  std::vector<uint8_t> frame(step * kHeight, 255);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) frame[y * step + x] = 102;
  }
  EXPECT_NEAR(meteredLevel(frame.data(), kWidth, kHeight, step, Metering::kCentreWeighted), 0.4,
              1e-12);
  EXPECT_EQ(meteredLevel(nullptr, kWidth, kHeight, kWidth, Metering::kAverage), 0.0);
  EXPECT_EQ(meteredLevel(frame.data(), 0, kHeight, step, Metering::kAverage), 0.0);
}

TEST(Metering, NamesRoundTripAndUnknownIsRefused) {
  for (auto metering : {Metering::kAverage, Metering::kCentreWeighted}) {
    EXPECT_EQ(parseMetering(meteringName(metering)), metering);
  }
  EXPECT_FALSE(parseMetering("spot").has_value());
  EXPECT_FALSE(parseMetering("").has_value());
}

}  // namespace
}  // namespace hdr_stereo::exposure
