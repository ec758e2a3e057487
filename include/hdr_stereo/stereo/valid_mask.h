#pragma once

// The valid mask: one bit per pixel, set where a disparity image has a valid
// disparity. Compact (1/8 byte a pixel) so that stereo_node can send it back
// to the camera with the frame's statistics, and the camera can choose the
// exposure settings whose valid pixels together cover most of the image.

#include <cstdint>
#include <vector>

#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::stereo {

struct ValidMask {
  int width = 0;
  int height = 0;
  // Row-major; pixel i is bit (i % 8) of byte i / 8; unused bits of the last byte are 0.
  std::vector<uint8_t> bits;

  bool empty() const { return width <= 0 || height <= 0; }
  bool test(int x, int y) const;
  // Pixels set.
  uint32_t count() const;
};

// Bytes a mask of width x height needs.
size_t validMaskBytes(int width, int height);

ValidMask validMaskOf(const DisparityImage& image);

// Throws std::invalid_argument naming both sizes when width, height or the
// byte count differ, so that masks of different images never mix.
void requireSameSize(const ValidMask& a, const ValidMask& b);
// a |= b.
void unite(ValidMask* a, const ValidMask& b);
// a &= b: the pixels both have.
void intersect(ValidMask* a, const ValidMask& b);
// a &= ~b: a's pixels that b does not have.
void subtract(ValidMask* a, const ValidMask& b);
// Pixels set in `candidate` but not in `covered`: what adding it would gain.
uint32_t countNew(const ValidMask& covered, const ValidMask& candidate);

}  // namespace hdr_stereo::stereo
