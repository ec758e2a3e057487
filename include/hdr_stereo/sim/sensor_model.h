#pragma once

// The image sensor the exposure method depends on: charge proportional to
// shutter time x luminance, photon (shot) noise with variance equal to the
// mean charge, read noise, a full well, analog gain, a 10-bit ADC and 8-bit
// output. Dynamic range = ADC full-scale charge / read noise (55 dB by
// default). Options a real sensor has (all off by default, which is the ideal
// sensor): a non-linear output response (companded or gamma), per-pixel gain
// and offset (PRNU, DSNU; a FixedPattern per eye) and dark current.
// Deterministic: the noise of a frame depends only on the seed and the frame's
// stream index.

#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hdr_stereo/common/enum_names.h"

namespace hdr_stereo::sim {

// How the ADC's charge reading becomes the 8-bit output.
enum class SensorResponse {
  // The top 8 bits of the 10-bit ADC (the ideal simulator of before).
  kLinear,
  // A knee curve as the MT9V022's companding mode: the signal is digitised
  // with 2 more bits (12), compressed piecewise linearly to 10 bits (slope 1
  // below code 256, 1/2 up to 1024, 1/8 above), output the top 8 bits. Dark
  // pixels get 4x finer steps, bright ones 2x coarser.
  kCompanded,
  // sRGB-like encoding of the 12-bit reading: 255 x (12.92 x below 0.0031308,
  // else 1.055 x^(1/2.4) - 0.055), x = reading / full scale.
  kGamma,
};

inline constexpr std::array kSensorResponseNames{
    common::EnumName<SensorResponse>{SensorResponse::kLinear, "linear"},
    common::EnumName<SensorResponse>{SensorResponse::kCompanded, "companded"},
    common::EnumName<SensorResponse>{SensorResponse::kGamma, "gamma"},
};

// "linear", "companded", "gamma"; throws std::invalid_argument naming the
// allowed values otherwise.
SensorResponse parseSensorResponse(const std::string& name);
std::string toString(SensorResponse response);

struct SensorParameters {
  double full_well_e = 10000.0;  // charge a pixel holds [electrons]
  // Charge that reaches the top ADC code at 0 dB; below the full well so that
  // saturated pixels read the top code, as cameras are set up.
  double adc_full_scale_e = 9000.0;
  double read_noise_e = 16.0;  // [electrons rms]; 20 log10(9000 / 16) = 55 dB
  // Charge per luminance and time at 0 dB [e- per (cd/m^2 s)]: with the
  // reference f/1.4-ish lens, a sunlit wall (~4000 cd/m^2) half fills the well
  // in 0.3 ms and a dim interior (~5 cd/m^2) needs ~40 ms at 12 dB.
  double electrons_per_cd_m2_s = 4167.0;
  int adc_bits = 10;
  int output_bits = 8;
  SensorResponse response = SensorResponse::kLinear;
  // Photo-response non-uniformity: rms of the per-pixel gain, relative (0.01 = 1 %).
  double prnu = 0.0;
  // Dark-signal non-uniformity: rms of the per-pixel offset [electrons].
  double dsnu_e = 0.0;
  // Mean dark current [electrons per second of shutter]; its charge has shot
  // noise like any other.
  double dark_current_e_per_s = 0.0;

  // 20 log10(ADC full scale / read noise) at 0 dB [dB].
  double dynamicRangeDb() const;
  // Empty when valid, else a message naming the bad value and its range.
  std::string validate() const;
};

// Per-pixel gain and offset of one sensor (one eye): fixed over frames.
struct FixedPattern {
  cv::Mat1f gain;      // relative gain per pixel (mean ~ the eye's gain ratio)
  cv::Mat1f offset_e;  // offset per pixel [electrons]
};

class SensorModel {
 public:
  explicit SensorModel(const SensorParameters& parameters = SensorParameters(), uint64_t seed = 1);

  const SensorParameters& parameters() const { return parameters_; }

  // The fixed pattern of eye `eye` for images of `size`: PRNU x `gain_ratio`
  // (e.g. the right eye's gain relative to the left's) and DSNU; drawn from
  // the seed and the eye. Empty when the sensor has neither and the ratio is 1.
  FixedPattern makeFixedPattern(const cv::Size& size, int eye, double gain_ratio = 1.0) const;

  // An 8-bit image of `luminance` [cd/m^2] (CV_32F) at this shutter and gain;
  // `stream` selects independent noise (e.g. 2 * frame + eye). `pattern`
  // (from makeFixedPattern for this size) may be null: no fixed pattern.
  void expose(const cv::Mat1f& luminance, double shutter_s, double gain_db, uint64_t stream,
              cv::Mat1b* image, const FixedPattern* pattern = nullptr) const;

  // Mean 10-bit ADC value, without noise and clipping, for this luminance.
  double meanAdc(double luminance_cd_m2, double shutter_s, double gain_db) const;
  // Output code of a noise-free ADC reading `adc` (in 10-bit ADC units, may
  // be fractional) through the response curve.
  int outputCode(double adc) const;

 private:
  SensorParameters parameters_;
  uint64_t seed_;
  std::vector<float> normal_;          // standard normal samples, indexed per stream
  std::vector<uint8_t> response_lut_;  // non-linear responses: fine reading -> output
};

}  // namespace hdr_stereo::sim
