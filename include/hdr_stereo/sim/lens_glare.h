#pragma once

// Veiling glare: a real lens scatters a few percent of the light reaching each
// image point over tens of pixels around it (stray light off the glass, the
// barrel and the sensor cover), so a bright doorway lifts the dark pixels next
// to it, exactly where bracketing would find the dark side of an edge. The
// point-spread function is modelled as
//   PSF = (1 - sum f_i) delta + sum f_i G(sigma_i),
// a sharp core plus wide Gaussian components (two of them give the long tail).
// Light scattered beyond the image border is lost; light from outside the
// field of view is not modelled.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace hdr_stereo::sim {

struct GlareComponent {
  double fraction = 0.0;  // share of every point's light in this component, 0..0.5
  double sigma_px = 0.0;  // its spread [pixels], 0.5..200
};

struct GlareParameters {
  std::vector<GlareComponent> components;  // empty: no glare

  bool enabled() const { return !components.empty(); }
  // Empty when valid, else a message naming the bad value and its range.
  std::string validate() const;
  // Share of a point's light that leaves its pixel (sum of the fractions).
  double scatteredFraction() const;
};

// Applies the PSF to `luminance` [cd/m^2] in place. Each wide component is
// computed on a copy reduced by a power of two (its Gaussian keeps >= 2
// pixels there) and interpolated back: a 30 px tail costs a blur of an
// image 64 times smaller.
void applyVeilingGlare(const GlareParameters& parameters, cv::Mat1f* luminance);

}  // namespace hdr_stereo::sim
