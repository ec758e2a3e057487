#include "hdr_stereo/sim/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::sim {

namespace {
constexpr size_t kNormalTableSize = size_t{1} << 21;  // power of two: indices wrap by mask
constexpr double kLutStepsPerAdc = 4.0;               // noise table resolution [1/ADC code]
// Non-linear responses digitise with 2 bits more than the linear ADC output
// (the MT9V022 companding mode reads 12 bits into its 10-bit output).
constexpr int kFineExtraBits = 2;

uint64_t splitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

double srgbEncode(double x) {
  return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}
}  // namespace

SensorResponse parseSensorResponse(const std::string& name) {
  return common::parseEnum(kSensorResponseNames, "sensor response", name);
}

std::string toString(SensorResponse response) {
  return common::enumName(kSensorResponseNames, response, "linear");
}

double SensorParameters::dynamicRangeDb() const {
  return 20.0 * std::log10(adc_full_scale_e / read_noise_e);
}

std::string SensorParameters::validate() const {
  std::ostringstream error;
  auto check = [&error](bool ok, const char* name, double value, const char* range) {
    if (!ok && error.str().empty()) {
      error << "sensor " << name << " = " << value << " (allowed " << range << ")";
    }
  };
  check(adc_bits >= 8 && adc_bits <= 14, "adc_bits", adc_bits, "8..14");
  check(output_bits >= 1 && output_bits <= 8 && output_bits <= adc_bits, "output_bits", output_bits,
        "1..min(8, adc_bits)");
  check(full_well_e > 0.0, "full_well_e", full_well_e, "> 0");
  check(adc_full_scale_e > 0.0, "adc_full_scale_e", adc_full_scale_e, "> 0");
  check(read_noise_e >= 0.0, "read_noise_e", read_noise_e, ">= 0");
  check(prnu >= 0.0 && prnu <= 0.2, "prnu", prnu, "0..0.2");
  check(dsnu_e >= 0.0 && dsnu_e <= 1000.0, "dsnu_e", dsnu_e, "0..1000 electrons");
  check(dark_current_e_per_s >= 0.0 && dark_current_e_per_s <= 1e6, "dark_current_e_per_s",
        dark_current_e_per_s, "0..1e6 electrons/s");
  return error.str();
}

SensorModel::SensorModel(const SensorParameters& parameters, uint64_t seed)
    : parameters_(parameters), seed_(seed), normal_(kNormalTableSize) {
  const std::string error = parameters.validate();
  if (!error.empty()) throw std::invalid_argument(error);
  cv::RNG rng(splitMix64(seed));
  cv::Mat1f samples(1, static_cast<int>(kNormalTableSize), normal_.data());
  rng.fill(samples, cv::RNG::NORMAL, 0.0, 1.0);

  if (parameters_.response == SensorResponse::kLinear) return;
  const int fine_bits = parameters_.adc_bits + kFineExtraBits;
  const int fine_count = 1 << fine_bits;
  const int shift = parameters_.adc_bits - parameters_.output_bits;
  const int out_max = (1 << parameters_.output_bits) - 1;
  response_lut_.resize(fine_count);
  for (int c = 0; c < fine_count; ++c) {
    int code = 0;
    if (parameters_.response == SensorResponse::kCompanded) {
      // Knees at 1/16 and 1/4 of the fine range; slopes 1, 1/2, 1/8 give
      // the adc_bits range exactly (N/16 + 3N/32 + 3N/32 = N/4).
      const int knee1 = fine_count >> 4, knee2 = fine_count >> 2;
      const int compressed = c < knee1   ? c
                             : c < knee2 ? knee1 + (c - knee1) / 2
                                         : knee1 + (knee2 - knee1) / 2 + (c - knee2) / 8;
      code = compressed >> shift;
    } else {
      const double x = static_cast<double>(c) / (fine_count - 1);
      code = static_cast<int>(out_max * srgbEncode(x) + 0.5);
    }
    response_lut_[c] = static_cast<uint8_t>(std::clamp(code, 0, out_max));
  }
}

FixedPattern SensorModel::makeFixedPattern(const cv::Size& size, int eye, double gain_ratio) const {
  FixedPattern pattern;
  if (parameters_.prnu <= 0.0 && parameters_.dsnu_e <= 0.0 && gain_ratio == 1.0) return pattern;
  cv::RNG rng(splitMix64(seed_ ^ splitMix64(0xf1c5ed00ull + static_cast<uint64_t>(eye))));
  pattern.gain.create(size);
  pattern.offset_e.create(size);
  rng.fill(pattern.gain, cv::RNG::NORMAL, 0.0, 1.0);
  rng.fill(pattern.offset_e, cv::RNG::NORMAL, 0.0, 1.0);
  pattern.gain = gain_ratio * (1.0 + parameters_.prnu * pattern.gain);
  pattern.offset_e *= parameters_.dsnu_e;
  return pattern;
}

double SensorModel::meanAdc(double luminance_cd_m2, double shutter_s, double gain_db) const {
  const double adc_max = std::ldexp(1.0, parameters_.adc_bits) - 1.0;
  const double adc_per_e = adc_max / parameters_.adc_full_scale_e * std::pow(10.0, gain_db / 20.0);
  return luminance_cd_m2 * shutter_s * parameters_.electrons_per_cd_m2_s * adc_per_e;
}

int SensorModel::outputCode(double adc) const {
  const int adc_max = (1 << parameters_.adc_bits) - 1;
  if (response_lut_.empty()) {
    const int shift = std::max(0, parameters_.adc_bits - parameters_.output_bits);
    return std::clamp(static_cast<int>(adc + 0.5), 0, adc_max) >> shift;
  }
  const int fine_max = static_cast<int>(response_lut_.size()) - 1;
  const double fine = adc * (1 << kFineExtraBits);
  return response_lut_[std::clamp(static_cast<int>(fine + 0.5), 0, fine_max)];
}

void SensorModel::expose(const cv::Mat1f& luminance, double shutter_s, double gain_db,
                         uint64_t stream, cv::Mat1b* image, const FixedPattern* pattern) const {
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

  const size_t mask = kNormalTableSize - 1;
  size_t index = splitMix64(seed_ ^ splitMix64(stream)) & mask;
  const float* normal = normal_.data();
  const float steps = static_cast<float>(kLutStepsPerAdc);
  const float well = static_cast<float>(well_adc);
  image->create(luminance.size());
  if (pattern && !pattern->gain.empty() && pattern->gain.size() != luminance.size()) {
    throw std::invalid_argument("sensor fixed pattern is for another image size");
  }
  const bool has_pattern = pattern && !pattern->gain.empty();
  if (response_lut_.empty() && !has_pattern && p.dark_current_e_per_s <= 0.0) {
    // The ideal sensor: linear, uniform, no dark current.
    const uint8_t top = static_cast<uint8_t>(adc_max >> shift);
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
    return;
  }

  // Output of a noisy reading `value` [ADC]: the top bits, or the response
  // curve on a reading with kFineExtraBits more bits.
  std::vector<uint8_t> linear_lut;
  const uint8_t* response = response_lut_.data();
  float fine_scale = static_cast<float>(1 << kFineExtraBits);
  int fine_max = static_cast<int>(response_lut_.size()) - 1;
  if (response_lut_.empty()) {
    linear_lut.resize(adc_max + 1);
    for (int c = 0; c <= adc_max; ++c) linear_lut[c] = static_cast<uint8_t>(c >> shift);
    response = linear_lut.data();
    fine_scale = 1.0f;
    fine_max = adc_max;
  }
  const uint8_t top = response[fine_max];
  const float dark_adc = static_cast<float>(p.dark_current_e_per_s * shutter_s * adc_per_e);
  const float adc_per_electron = static_cast<float>(adc_per_e);
  for (int v = 0; v < luminance.rows; ++v) {
    const float* in = luminance.ptr<float>(v);
    const float* gain = has_pattern ? pattern->gain.ptr<float>(v) : nullptr;
    const float* offset = has_pattern ? pattern->offset_e.ptr<float>(v) : nullptr;
    uint8_t* out = image->ptr<uint8_t>(v);
    for (int u = 0; u < luminance.cols; ++u, index = (index + 1) & mask) {
      float mean = in[u] * adc_per_luminance;
      if (gain) mean = mean * gain[u] + offset[u] * adc_per_electron;
      mean = std::max(0.0f, mean + dark_adc);
      if (mean >= saturated) {
        out[u] = top;
        continue;
      }
      const float value =
          std::min(mean + lut[static_cast<size_t>(mean * steps)] * normal[index], well);
      const int code = std::clamp(static_cast<int>(value * fine_scale + 0.5f), 0, fine_max);
      out[u] = response[code];
    }
  }
}

}  // namespace hdr_stereo::sim
