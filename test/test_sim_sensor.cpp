// Sensor physics of the simulator: linear response, shot noise, saturation.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/sensor_model.h"

namespace hdr_stereo::sim {
namespace {

constexpr double kLuminance = 50.0;  // [cd/m^2]

double meanOf(const cv::Mat1b& image) {
  return cv::mean(image)[0];
}

TEST(SensorModel, DynamicRangeIsAbout55Db) {
  EXPECT_NEAR(SensorParameters().dynamicRangeDb(), 55.0, 0.5);
}

TEST(SensorModel, DoublingTheShutterDoublesTheMeanBelowSaturation) {
  const SensorModel sensor;
  const cv::Mat1f flat(200, 200, static_cast<float>(kLuminance));
  for (double shutter : {0.2e-3, 0.5e-3, 1e-3}) {
    cv::Mat1b once, twice;
    sensor.expose(flat, shutter, 0.0, 1, &once);
    sensor.expose(flat, 2.0 * shutter, 0.0, 2, &twice);
    // The 8-bit output drops the ADC's two low bits: mean code = adc/4 - 3/8.
    const double a = meanOf(once) + 0.375, b = meanOf(twice) + 0.375;
    ASSERT_LT(meanOf(twice), 240.0);
    // Standard error of a 40000-pixel mean is < 0.02 codes: 1% is many sigmas.
    EXPECT_NEAR(b / a, 2.0, 0.02) << "shutter " << shutter << ": " << a << " -> " << b;
  }
}

TEST(SensorModel, GainMultipliesLikeShutter) {
  const SensorModel sensor;
  const cv::Mat1f flat(200, 200, static_cast<float>(kLuminance));
  cv::Mat1b base, gained;
  sensor.expose(flat, 0.4e-3, 0.0, 1, &base);
  sensor.expose(flat, 0.4e-3, 20.0 * std::log10(2.0), 2, &gained);
  EXPECT_NEAR((meanOf(gained) + 0.375) / (meanOf(base) + 0.375), 2.0, 0.02);
}

TEST(SensorModel, NoiseVarianceGrowsLinearlyWithTheMean) {
  const SensorModel sensor;
  const double gain_db = 12.0;  // larger codes per electron: the shot noise is well resolved
  std::vector<double> means, variances;
  for (double shutter = 0.4e-3; shutter <= 10e-3; shutter *= 1.3) {
    const cv::Mat1f flat(256, 256, static_cast<float>(kLuminance));
    cv::Mat1b image;
    sensor.expose(flat, shutter, gain_db, 3, &image);
    cv::Scalar mean, stddev;
    cv::meanStdDev(image, mean, stddev);
    if (mean[0] < 10.0 || mean[0] > 230.0) continue;
    means.push_back(mean[0]);
    variances.push_back(stddev[0] * stddev[0]);
  }
  ASSERT_GE(means.size(), 5u);
  // Least squares var = a + b * mean.
  const double n = static_cast<double>(means.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < means.size(); ++i) {
    sx += means[i];
    sy += variances[i];
    sxx += means[i] * means[i];
    sxy += means[i] * variances[i];
    syy += variances[i] * variances[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double r = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
  // In 8-bit codes: var = (adc_per_e * mean_adc + ...) / 16, mean = mean_adc / 4.
  const SensorParameters p;
  const double adc_per_e = 1023.0 / p.adc_full_scale_e * std::pow(10.0, gain_db / 20.0);
  const double expected_slope = adc_per_e / 4.0;
  std::printf("noise: %zu levels, variance = %.3f + %.4f * mean (expected slope %.4f), r = %.4f\n",
              means.size(), (sy - slope * sx) / n, slope, expected_slope, r);
  EXPECT_GT(r, 0.995);
  EXPECT_NEAR(slope, expected_slope, 0.1 * expected_slope);
}

TEST(SensorModel, SaturatesAtTheTopCode) {
  const SensorModel sensor;
  const cv::Mat1f bright(64, 64, 1e5f);
  cv::Mat1b image;
  sensor.expose(bright, 0.01, 0.0, 1, &image);
  double lo, hi;
  cv::minMaxLoc(image, &lo, &hi);
  EXPECT_EQ(lo, 255.0);
  const cv::Mat1f dark(64, 64, 0.0f);
  sensor.expose(dark, 0.01, 0.0, 1, &image);
  EXPECT_LT(meanOf(image), 1.0);
}

TEST(SensorModel, DeterministicPerSeedAndStream) {
  const SensorModel a(SensorParameters(), 5), b(SensorParameters(), 5), c(SensorParameters(), 6);
  const cv::Mat1f flat(64, 64, static_cast<float>(kLuminance));
  cv::Mat1b ia, ib, ic, id;
  a.expose(flat, 1e-3, 0.0, 9, &ia);
  b.expose(flat, 1e-3, 0.0, 9, &ib);
  c.expose(flat, 1e-3, 0.0, 9, &ic);
  a.expose(flat, 1e-3, 0.0, 10, &id);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(ia, id, cv::NORM_L1), 0.0);
}

// The same linearity through the whole simulated camera, on a real scene.
TEST(SimStereoCamera, DoublingTheShutterDoublesTheSceneMean) {
  camera::SimStereoCameraOptions options;
  options.response_delay_s = 0.0;
  options.initial_exposure = {50e-6, 0.0};
  camera::SimStereoCamera cam(shippedScenesDirectory() + "/corner_lamp.yaml", options);
  camera::StereoFrame frame;
  std::string error;
  ASSERT_TRUE(cam.grab(&frame, &error));
  const cv::Mat left_half = frame.left(cv::Rect(0, 0, 300, 480));  // the lamp-lit partition
  const double a = cv::mean(left_half)[0] + 0.375;
  cam.commandExposure({100e-6, 0.0});
  ASSERT_TRUE(cam.grab(&frame, &error));
  const cv::Mat lit = frame.left(cv::Rect(0, 0, 300, 480));
  double lo, hi;
  cv::minMaxLoc(lit, &lo, &hi);
  ASSERT_LT(hi, 250.0);
  const double b = cv::mean(lit)[0] + 0.375;
  std::printf("lit partition mean: %.2f at 50 us, %.2f at 100 us\n", a - 0.375, b - 0.375);
  EXPECT_NEAR(b / a, 2.0, 0.04);
}

}  // namespace
}  // namespace hdr_stereo::sim
