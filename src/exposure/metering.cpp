#include "hdr_stereo/exposure/metering.h"

#include <cmath>

namespace hdr_stereo::exposure {

std::optional<Metering> parseMetering(const std::string& name) {
  return common::findEnum(kMeteringNames, name);
}

std::string meteringName(Metering metering) {
  return common::enumName(kMeteringNames, metering);
}

double meteredLevel(const uint8_t* data, int width, int height, size_t step, Metering metering) {
  if (data == nullptr || width <= 0 || height <= 0) return 0.0;
  // The central ellipse: semi-axes a quarter of the width and of the height.
  const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
  const double ax = 0.25 * width, ay = 0.25 * height;
  double total = 0.0, centre = 0.0;
  uint64_t centre_pixels = 0;
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = data + static_cast<size_t>(y) * step;
    uint64_t row_sum = 0;
    for (int x = 0; x < width; ++x) row_sum += row[x];
    total += static_cast<double>(row_sum);
    if (metering != Metering::kCentreWeighted) continue;
    const double dy = (y - cy) / ay;
    if (dy * dy > 1.0) continue;
    // The row's span inside the ellipse: |x - cx| <= ax sqrt(1 - dy^2).
    const double half = ax * std::sqrt(1.0 - dy * dy);
    for (int x = 0; x < width; ++x) {
      if (std::abs(x - cx) <= half) {
        centre += row[x];
        ++centre_pixels;
      }
    }
  }
  const double average = total / (static_cast<double>(width) * height) / 255.0;
  if (metering != Metering::kCentreWeighted || centre_pixels == 0) return average;
  return kCentreWeight * centre / static_cast<double>(centre_pixels) / 255.0 +
         (1.0 - kCentreWeight) * average;
}

}  // namespace hdr_stereo::exposure
