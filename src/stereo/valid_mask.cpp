#include "hdr_stereo/stereo/valid_mask.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hdr_stereo::stereo {
namespace {

uint32_t popcount(uint8_t byte) {
  return static_cast<uint32_t>(std::bitset<8>(byte).count());
}

}  // namespace

bool ValidMask::test(int x, int y) const {
  const size_t i = static_cast<size_t>(y) * width + x;
  return (bits[i / 8] >> (i % 8)) & 1u;
}

uint32_t ValidMask::count() const {
  uint32_t n = 0;
  for (uint8_t byte : bits) n += popcount(byte);
  return n;
}

size_t validMaskBytes(int width, int height) {
  return (static_cast<size_t>(std::max(width, 0)) * std::max(height, 0) + 7) / 8;
}

ValidMask validMaskOf(const DisparityImage& image) {
  if (image.disparity.type() != CV_32FC1) {
    throw std::invalid_argument("valid mask: disparity must be CV_32FC1");
  }
  ValidMask mask;
  mask.width = image.disparity.cols;
  mask.height = image.disparity.rows;
  mask.bits.assign(validMaskBytes(mask.width, mask.height), 0);
  size_t i = 0;
  for (int y = 0; y < mask.height; ++y) {
    const float* d = image.disparity.ptr<float>(y);
    for (int x = 0; x < mask.width; ++x, ++i) {
      if (!std::isnan(d[x])) mask.bits[i / 8] |= static_cast<uint8_t>(1u << (i % 8));
    }
  }
  return mask;
}

void requireSameSize(const ValidMask& a, const ValidMask& b) {
  if (a.width != b.width || a.height != b.height || a.bits.size() != b.bits.size() ||
      a.bits.size() != validMaskBytes(a.width, a.height)) {
    throw std::invalid_argument(
        "valid masks differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
        " (" + std::to_string(a.bits.size()) + " bytes) and " + std::to_string(b.width) + "x" +
        std::to_string(b.height) + " (" + std::to_string(b.bits.size()) + " bytes)");
  }
}

void unite(ValidMask* a, const ValidMask& b) {
  requireSameSize(*a, b);
  for (size_t i = 0; i < a->bits.size(); ++i) a->bits[i] |= b.bits[i];
}

void intersect(ValidMask* a, const ValidMask& b) {
  requireSameSize(*a, b);
  for (size_t i = 0; i < a->bits.size(); ++i) a->bits[i] &= b.bits[i];
}

void subtract(ValidMask* a, const ValidMask& b) {
  requireSameSize(*a, b);
  for (size_t i = 0; i < a->bits.size(); ++i) a->bits[i] &= static_cast<uint8_t>(~b.bits[i]);
}

uint32_t countNew(const ValidMask& covered, const ValidMask& candidate) {
  requireSameSize(covered, candidate);
  uint32_t n = 0;
  for (size_t i = 0; i < covered.bits.size(); ++i) {
    n += popcount(static_cast<uint8_t>(candidate.bits[i] & ~covered.bits[i]));
  }
  return n;
}

}  // namespace hdr_stereo::stereo
