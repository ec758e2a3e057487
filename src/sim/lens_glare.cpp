#include "hdr_stereo/sim/lens_glare.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hdr_stereo::sim {

namespace {
// [reduced pixels]: a point's light moves at most to its block's centre,
// sigma / 4 away; the Gaussian still spans several reduced pixels.
constexpr double kMinSigmaAtReducedScale = 2.0;
constexpr int kMaxReduction = 16;

int reductionFor(double sigma_px) {
  int factor = 1;
  while (factor < kMaxReduction && sigma_px / (2 * factor) >= kMinSigmaAtReducedScale) factor *= 2;
  return factor;
}

cv::Size reducedSize(const cv::Size& size, int factor) {
  return {(size.width + factor - 1) / factor, (size.height + factor - 1) / factor};
}
}  // namespace

std::string GlareParameters::validate() const {
  std::ostringstream error;
  for (size_t i = 0; i < components.size(); ++i) {
    const GlareComponent& c = components[i];
    if (!(c.fraction >= 0.0 && c.fraction <= 0.5)) {
      error << "glare component " << i << " fraction = " << c.fraction << " (allowed 0..0.5)";
      return error.str();
    }
    if (!(c.sigma_px >= 0.5 && c.sigma_px <= 200.0)) {
      error << "glare component " << i << " sigma_px = " << c.sigma_px << " (allowed 0.5..200)";
      return error.str();
    }
  }
  if (scatteredFraction() > 0.5) {
    error << "glare fractions sum to " << scatteredFraction() << " (allowed <= 0.5)";
  }
  return error.str();
}

double GlareParameters::scatteredFraction() const {
  double sum = 0.0;
  for (const auto& c : components) sum += c.fraction;
  return sum;
}

void applyVeilingGlare(const GlareParameters& parameters, cv::Mat1f* luminance) {
  if (!parameters.enabled() || luminance->empty()) return;
  const cv::Size size = luminance->size();
  // Components from the widest (most reduced) to the narrowest: each level's
  // veil is carried up to the next level's size and summed there, so the
  // full-size image is read once for the reductions and written once.
  std::vector<GlareComponent> components = parameters.components;
  std::sort(
      components.begin(), components.end(),
      [](const GlareComponent& a, const GlareComponent& b) { return a.sigma_px < b.sigma_px; });
  // Reductions of the image, finest first; INTER_AREA averages whole blocks,
  // so the reduced images keep the mean and the veil the energy.
  std::vector<int> factors;
  for (const auto& c : components) factors.push_back(reductionFor(c.sigma_px));
  std::vector<cv::Mat1f> reduced(components.size());
  cv::Mat1f previous = *luminance;
  int previous_factor = 1;
  for (size_t i = 0; i < components.size(); ++i) {
    if (factors[i] == previous_factor) {
      reduced[i] = previous;
    } else {
      cv::resize(previous, reduced[i], reducedSize(size, factors[i]), 0, 0, cv::INTER_AREA);
    }
    previous = reduced[i];
    previous_factor = factors[i];
  }
  cv::Mat1f veil, blurred;
  for (size_t k = components.size(); k-- > 0;) {
    if (!veil.empty() && veil.size() != reduced[k].size()) {
      cv::Mat1f up;
      cv::resize(veil, up, reduced[k].size(), 0, 0, cv::INTER_LINEAR);
      veil = up;
    }
    const double sigma = components[k].sigma_px / factors[k];
    // Zero outside the image: scattered light that leaves the sensor is lost.
    cv::GaussianBlur(reduced[k], blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
    if (veil.empty()) {
      veil = blurred * components[k].fraction;
    } else {
      cv::scaleAdd(blurred, components[k].fraction, veil, veil);
    }
  }
  if (veil.size() != size) {
    cv::Mat1f up;
    cv::resize(veil, up, size, 0, 0, cv::INTER_LINEAR);
    veil = up;
  }
  cv::scaleAdd(*luminance, 1.0 - parameters.scatteredFraction(), veil, *luminance);
}

}  // namespace hdr_stereo::sim
