#pragma once

// The image sensor the exposure method depends on: charge proportional to
// shutter time x luminance, photon (shot) noise with variance equal to the
// mean charge, read noise, a full well, analog gain, a 10-bit ADC and 8-bit
// output (the top 8 bits). Dynamic range = ADC full-scale charge / read noise
// (55 dB by default).
// Deterministic: the noise of a frame depends only on the seed and the frame's
// stream index.

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace hdr_stereo {
namespace sim {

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

  // 20 log10(ADC full scale / read noise) at 0 dB [dB].
  double dynamicRangeDb() const;
};

class SensorModel {
 public:
  explicit SensorModel(const SensorParameters& parameters = SensorParameters(), uint64_t seed = 1);

  const SensorParameters& parameters() const { return parameters_; }

  // An 8-bit image of `luminance` [cd/m^2] (CV_32F) at this shutter and gain;
  // `stream` selects independent noise (e.g. 2 * frame + eye).
  void expose(const cv::Mat1f& luminance, double shutter_s, double gain_db, uint64_t stream,
              cv::Mat1b* image) const;

  // Mean 10-bit ADC value, without noise and clipping, for this luminance.
  double meanAdc(double luminance_cd_m2, double shutter_s, double gain_db) const;

 private:
  SensorParameters parameters_;
  uint64_t seed_;
  std::vector<float> normal_;  // standard normal samples, indexed per stream
};

}  // namespace sim
}  // namespace hdr_stereo
