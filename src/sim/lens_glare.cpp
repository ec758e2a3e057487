#include "hdr_stereo/sim/lens_glare.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace hdr_stereo {
namespace sim {

namespace {
constexpr double kMinSigmaAtReducedScale = 2.0;  // [reduced pixels]: a point moves <= sigma / 4
constexpr int kMaxReduction = 16;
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
  cv::Mat1f veil(size, 0.0f);
  cv::Mat1f reduced, blurred, restored;
  for (const auto& component : parameters.components) {
    if (component.fraction <= 0.0) continue;
    int factor = 1;
    while (factor < kMaxReduction && component.sigma_px / (2 * factor) >= kMinSigmaAtReducedScale)
      factor *= 2;
    const double sigma = component.sigma_px / factor;
    if (factor > 1) {
      // INTER_AREA averages whole blocks: the reduced image keeps the mean,
      // so the total energy survives the round trip.
      cv::resize(*luminance, reduced,
                 cv::Size((size.width + factor - 1) / factor, (size.height + factor - 1) / factor),
                 0, 0, cv::INTER_AREA);
    } else {
      reduced = *luminance;
    }
    // Zero outside the image: scattered light that leaves the sensor is lost.
    cv::GaussianBlur(reduced, blurred, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
    if (factor > 1) {
      cv::resize(blurred, restored, size, 0, 0, cv::INTER_LINEAR);
    } else {
      restored = blurred;
    }
    cv::scaleAdd(restored, component.fraction, veil, veil);
  }
  cv::scaleAdd(*luminance, 1.0 - parameters.scatteredFraction(), veil, *luminance);
}

}  // namespace sim
}  // namespace hdr_stereo
