#include "hdr_stereo/sim/sensor_model.h"

#include <algorithm>
#include <cmath>

namespace hdr_stereo {
namespace sim {

namespace {
constexpr size_t kNormalTableSize = size_t{1} << 21;  // power of two: indices wrap by mask
constexpr double kLutStepsPerAdc = 4.0;               // noise table resolution [1/ADC code]

uint64_t splitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

double SensorParameters::dynamicRangeDb() const {
  return 20.0 * std::log10(adc_full_scale_e / read_noise_e);
}

SensorModel::SensorModel(const SensorParameters& parameters, uint64_t seed)
    : parameters_(parameters), seed_(seed), normal_(kNormalTableSize) {
  cv::RNG rng(splitMix64(seed));
  cv::Mat1f samples(1, static_cast<int>(kNormalTableSize), normal_.data());
  rng.fill(samples, cv::RNG::NORMAL, 0.0, 1.0);
}

double SensorModel::meanAdc(double luminance_cd_m2, double shutter_s, double gain_db) const {
  const double adc_max = std::ldexp(1.0, parameters_.adc_bits) - 1.0;
  const double adc_per_e = adc_max / parameters_.adc_full_scale_e * std::pow(10.0, gain_db / 20.0);
  return luminance_cd_m2 * shutter_s * parameters_.electrons_per_cd_m2_s * adc_per_e;
}

void SensorModel::expose(const cv::Mat1f& luminance, double shutter_s, double gain_db,
                         uint64_t stream, cv::Mat1b* image) const {
  const SensorParameters& p = parameters_;
  const int adc_max = (1 << p.adc_bits) - 1;
  const int shift = std::max(0, p.adc_bits - p.output_bits);
  const double adc_per_e = adc_max / p.adc_full_scale_e * std::pow(10.0, gain_db / 20.0);
  const float adc_per_luminance =
      static_cast<float>(shutter_s * p.electrons_per_cd_m2_s * adc_per_e);
  // Noise sigma [ADC] against mean [ADC]: sqrt(charge + read^2) electrons.
  auto sigma = [&](double mean_adc) {
    return adc_per_e * std::sqrt(mean_adc / adc_per_e + p.read_noise_e * p.read_noise_e);
  };
  // Beyond this mean a pixel reads the top code whatever the noise; the well
  // holds at most full_well_e.
  const double well_adc = p.full_well_e * adc_per_e;
  const float saturated = static_cast<float>(std::min(adc_max + 6.0 * sigma(adc_max), well_adc));
  std::vector<float> lut(static_cast<size_t>(saturated * kLutStepsPerAdc) + 2);
  for (size_t i = 0; i < lut.size(); ++i) lut[i] = static_cast<float>(sigma(i / kLutStepsPerAdc));

  const uint8_t top = static_cast<uint8_t>(adc_max >> shift);
  const size_t mask = kNormalTableSize - 1;
  size_t index = splitMix64(seed_ ^ splitMix64(stream)) & mask;
  const float* normal = normal_.data();
  const float steps = static_cast<float>(kLutStepsPerAdc);
  const float well = static_cast<float>(well_adc);
  image->create(luminance.size());
  for (int v = 0; v < luminance.rows; ++v) {
    const float* in = luminance.ptr<float>(v);
    uint8_t* out = image->ptr<uint8_t>(v);
    for (int u = 0; u < luminance.cols; ++u, index = (index + 1) & mask) {
      const float mean = std::max(0.0f, in[u] * adc_per_luminance);
      if (mean >= saturated) {
        out[u] = top;
        continue;
      }
      const float value =
          std::min(mean + lut[static_cast<size_t>(mean * steps)] * normal[index], well);
      const int code = std::clamp(static_cast<int>(value + 0.5f), 0, adc_max);
      out[u] = static_cast<uint8_t>(code >> shift);
    }
  }
}

}  // namespace sim
}  // namespace hdr_stereo
