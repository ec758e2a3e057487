// The costs a real camera pays (the realistic preset), each against a closed-form value:
// the sensor's response curves, fixed-pattern noise and dark current, the
// lens's veiling glare, and odometry-like pose noise.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <vector>

#include "hdr_stereo/sim/lens_glare.h"
#include "hdr_stereo/sim/odometry_noise.h"
#include "hdr_stereo/sim/sensor_model.h"

namespace hdr_stereo::sim {
namespace {

SensorParameters withResponse(SensorResponse response) {
  SensorParameters p;
  p.response = response;
  return p;
}

// --- Response curves -------------------------------------------------------

TEST(SensorResponseCurve, LinearIsTheTopEightBits) {
  const SensorModel sensor(withResponse(SensorResponse::kLinear));
  for (int adc : {0, 3, 4, 100, 512, 1023}) EXPECT_EQ(sensor.outputCode(adc), adc >> 2) << adc;
}

TEST(SensorResponseCurve, CompandedKneesAtTheMt9v022Segments) {
  const SensorModel sensor(withResponse(SensorResponse::kCompanded));
  // 12-bit reading c = 4 x adc; 10-bit companded: c below 256, 256 + (c - 256) / 2
  // below 1024, 640 + (c - 1024) / 8 above; output the top 8 bits.
  struct Case {
    double adc;
    int code;
  };
  for (const Case& c : {Case{0, 0}, Case{10, 10}, Case{63.75, 63}, Case{100, (256 + 72) / 4},
                        Case{255.75, 159}, Case{512, (640 + 128) / 4}, Case{1023.75, 255}}) {
    EXPECT_EQ(sensor.outputCode(c.adc), c.code) << "adc " << c.adc;
  }
  // Finer steps than linear in the dark, coarser in the light.
  EXPECT_GT(sensor.outputCode(40), 4 * SensorModel().outputCode(40) - 4);
}

TEST(SensorResponseCurve, GammaIsSrgb) {
  const SensorModel sensor(withResponse(SensorResponse::kGamma));
  for (double adc : {0.0, 1.0, 10.0, 100.0, 511.5, 1000.0, 1023.75}) {
    const double x = std::round(adc * 4.0) / 4095.0;
    const double srgb = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
    EXPECT_EQ(sensor.outputCode(adc), static_cast<int>(255 * srgb + 0.5)) << "adc " << adc;
  }
}

TEST(SensorResponseCurve, ExposedImagesFollowTheCurve) {
  // The median of a flat noisy image is the curve's code of the mean reading
  // (the curve is monotonic and the noise symmetric), for each response.
  for (auto response :
       {SensorResponse::kLinear, SensorResponse::kCompanded, SensorResponse::kGamma}) {
    const SensorModel sensor(withResponse(response));
    for (double luminance : {0.5, 5.0, 50.0}) {
      const cv::Mat1f flat(100, 100, static_cast<float>(luminance));
      cv::Mat1b image;
      sensor.expose(flat, 0.005, 0.0, 7, &image);
      std::vector<uint8_t> values(image.begin(), image.end());
      std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
      const int expected = sensor.outputCode(sensor.meanAdc(luminance, 0.005, 0.0));
      EXPECT_NEAR(values[values.size() / 2], expected, 1)
          << toString(response) << " at " << luminance << " cd/m^2";
    }
  }
}

TEST(SensorResponseCurve, NamesParseAndBadNamesAreRefused) {
  EXPECT_EQ(parseSensorResponse("gamma"), SensorResponse::kGamma);
  EXPECT_EQ(parseSensorResponse("companded"), SensorResponse::kCompanded);
  EXPECT_THROW(parseSensorResponse("log"), std::invalid_argument);
  SensorParameters bad;
  bad.prnu = 0.5;
  EXPECT_NE(bad.validate().find("prnu = 0.5"), std::string::npos) << bad.validate();
  EXPECT_THROW(SensorModel{bad}, std::invalid_argument);
}

// --- Fixed-pattern noise and dark current ------------------------------------

// Mean of `frames` exposures (independent temporal noise), as floats.
cv::Mat1f averaged(const SensorModel& sensor, const cv::Mat1f& luminance, double shutter,
                   double gain_db, const FixedPattern* pattern, int frames) {
  cv::Mat1f sum(luminance.size(), 0.0f);
  cv::Mat1b image;
  for (int f = 0; f < frames; ++f) {
    sensor.expose(luminance, shutter, gain_db, 100 + f, &image, pattern);
    cv::Mat1f as_float;
    image.convertTo(as_float, CV_32F);
    sum += as_float;
  }
  return sum / frames;
}

double spatialStd(const cv::Mat1f& image) {
  cv::Scalar mean, std;
  cv::meanStdDev(image, mean, std);
  return std[0];
}

TEST(SensorFixedPattern, PrnuIsAPerPixelGainOfTheGivenSpread) {
  SensorParameters p;
  p.prnu = 0.02;
  const SensorModel sensor(p, 3), uniform(SensorParameters(), 3);
  const cv::Size size(128, 128);
  const FixedPattern pattern = sensor.makeFixedPattern(size, 0);
  cv::Scalar mean, std;
  cv::meanStdDev(pattern.gain, mean, std);
  EXPECT_NEAR(mean[0], 1.0, 0.002);
  EXPECT_NEAR(std[0], 0.02, 0.001);
  // In the images: a flat field at ~ half scale (code ~128) averaged over 32
  // frames; spatial variance = (prnu x mean)^2 + the temporal residual, which
  // the uniform sensor measures alone.
  const double luminance = 4500.0 / (0.005 * p.electrons_per_cd_m2_s);  // 4500 e-
  const cv::Mat1f flat(size, static_cast<float>(luminance));
  const cv::Mat1f with = averaged(sensor, flat, 0.005, 0.0, &pattern, 32);
  const cv::Mat1f without = averaged(uniform, flat, 0.005, 0.0, nullptr, 32);
  const double level = cv::mean(with)[0] + 0.375;
  const double residual = spatialStd(without);
  const double measured = std::sqrt(std::pow(spatialStd(with), 2) - residual * residual);
  EXPECT_NEAR(measured / level, 0.02, 0.002) << "level " << level << " residual " << residual;
}

TEST(SensorFixedPattern, DsnuIsAPerPixelOffsetAndDarkCurrentGrowsWithTheShutter) {
  SensorParameters p;
  p.dsnu_e = 40.0;
  p.dark_current_e_per_s = 20000.0;
  const SensorModel sensor(p, 5);
  const cv::Size size(128, 128);
  const FixedPattern pattern = sensor.makeFixedPattern(size, 1);
  cv::Scalar mean, std;
  cv::meanStdDev(pattern.offset_e, mean, std);
  EXPECT_NEAR(mean[0], 0.0, 1.0);
  EXPECT_NEAR(std[0], 40.0, 2.0);
  const cv::Mat1f dark(size, 0.0f);
  // 8-bit code per electron at 0 dB: 1023 / 9000 / 4.
  const double code_per_e = 1023.0 / 9000.0 / 4.0;
  for (double shutter : {0.01, 0.02, 0.04}) {
    // Dark charge 200, 400, 800 e-: mean code = charge x code_per_e - 3/8
    // (the dropped low bits), DSNU offsets average out.
    const cv::Mat1f image = averaged(sensor, dark, shutter, 0.0, &pattern, 16);
    const double expected = p.dark_current_e_per_s * shutter * code_per_e - 0.375;
    EXPECT_NEAR(cv::mean(image)[0], expected, 0.05 * expected + 0.1) << "shutter " << shutter;
  }
  // At 800 e- (code ~23) the offsets show: spread ~ 40 e- = 1.1 codes over
  // the temporal residual of a 16-frame mean (shot + read, 0.2 codes).
  const cv::Mat1f image = averaged(sensor, dark, 0.04, 0.0, &pattern, 16);
  const double temporal = std::sqrt(800.0 + 16.0 * 16.0) * code_per_e / 4.0;
  const double measured = std::sqrt(std::pow(spatialStd(image), 2) - temporal * temporal);
  EXPECT_NEAR(measured, 40.0 * code_per_e, 0.15 * 40.0 * code_per_e);
}

TEST(SensorFixedPattern, EyeGainRatioScalesTheSignal) {
  const SensorModel sensor(SensorParameters(), 9);
  const cv::Size size(128, 128);
  const FixedPattern left = sensor.makeFixedPattern(size, 0, 1.0);
  const FixedPattern right = sensor.makeFixedPattern(size, 1, 1.05);
  EXPECT_TRUE(left.gain.empty());  // nothing to apply: the ideal path
  const cv::Mat1f flat(size, 20.0f);
  cv::Mat1b a, b;
  sensor.expose(flat, 0.005, 0.0, 1, &a, &left);
  sensor.expose(flat, 0.005, 0.0, 2, &b, &right);
  EXPECT_NEAR((cv::mean(b)[0] + 0.375) / (cv::mean(a)[0] + 0.375), 1.05, 0.005);
}

// --- Veiling glare ------------------------------------------------------------

TEST(VeilingGlare, PointSourceKeepsItsEnergyAndSpreadsTheTail) {
  GlareParameters glare;
  glare.components = {{0.02, 8.0}, {0.02, 40.0}};
  ASSERT_EQ(glare.validate(), "");
  cv::Mat1f image(480, 640, 0.0f);
  const double power = 1e6;
  image(240, 320) = static_cast<float>(power);
  applyVeilingGlare(glare, &image);
  // Far from the border, almost all energy stays in the image (the 40 px
  // component loses ~0 beyond 240 px).
  EXPECT_NEAR(cv::sum(image)[0] / power, 1.0, 0.01);
  EXPECT_NEAR(image(240, 320) / power, 0.96, 0.005);
  // Energy beyond radius r of a 2-D Gaussian: exp(-r^2 / (2 sigma^2)).
  auto outside = [&](double r) {
    double sum = 0.0;
    for (int v = 0; v < image.rows; ++v) {
      for (int u = 0; u < image.cols; ++u) {
        if (std::hypot(u - 320.0, v - 240.0) > r) sum += image(v, u);
      }
    }
    return sum / power;
  };
  for (double r : {10.0, 30.0, 60.0}) {
    const double expected =
        0.02 * std::exp(-r * r / (2 * 8.0 * 8.0)) + 0.02 * std::exp(-r * r / (2 * 40.0 * 40.0));
    // The components are blurred at reduced scale: a point's energy moves to
    // its block's centre (up to sigma / 4 away), a few % of the tail.
    EXPECT_NEAR(outside(r), expected, 0.1 * expected) << "radius " << r;
  }
}

TEST(VeilingGlare, BrightDoorwayLiftsTheDarkSideOfItsEdge) {
  GlareParameters glare;
  glare.components = {{0.02, 8.0}, {0.02, 40.0}};
  cv::Mat1f image(480, 640, 1.0f);
  image(cv::Rect(0, 0, 320, 480)) = 1000.0f;  // bright left half
  applyVeilingGlare(glare, &image);
  // 10 px into the dark half: each component's half-plane integral,
  // 0.02 x 1000 x Phi(-10 / sigma), ~2 + ~8, dwarfs the dark side's own 1 cd/m^2.
  auto half_plane = [](double sigma) { return 0.5 * std::erfc(10.0 / sigma / std::sqrt(2.0)); };
  const double expected = 0.96 + 0.02 * 1000 * (half_plane(8.0) + half_plane(40.0));
  EXPECT_NEAR(image(240, 330), expected, 0.1 * expected);
}

TEST(VeilingGlare, BadComponentsAreRefused) {
  GlareParameters glare;
  glare.components = {{0.6, 10.0}};
  EXPECT_NE(glare.validate().find("fraction = 0.6"), std::string::npos);
  glare.components = {{0.01, 1000.0}};
  EXPECT_NE(glare.validate().find("sigma_px = 1000"), std::string::npos);
}

// --- Odometry-like pose noise --------------------------------------------------

TEST(OdometryNoise, ErrorGrowsWithTheSquareRootOfDistance) {
  OdometryNoiseParameters p;
  p.position_m_per_sqrt_m = 0.01;
  p.yaw_deg_per_sqrt_m = 0.1;
  const int runs = 2000;
  double sum_x2 = 0.0, sum_yaw2 = 0.0;
  for (int run = 0; run < runs; ++run) {
    OdometryNoise noise(p, run);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int step = 0; step <= 100; ++step) {  // 100 m in 1 m steps
      pose.translation() = Eigen::Vector3d(step, 0, 0);
      noise.reported(pose);
    }
    sum_x2 += noise.positionError().x() * noise.positionError().x();
    sum_yaw2 += noise.yawErrorRad() * noise.yawErrorRad();
  }
  // After 100 m: sigma = 0.01 x 10 = 0.1 m and 1 degree (2000 runs: +-3 % std error).
  EXPECT_NEAR(std::sqrt(sum_x2 / runs), 0.1, 0.01);
  EXPECT_NEAR(std::sqrt(sum_yaw2 / runs) * 180 / M_PI, 1.0, 0.1);
}

TEST(OdometryNoise, StandingStillAddsNoError) {
  OdometryNoiseParameters p;
  p.position_m_per_sqrt_m = 0.05;
  OdometryNoise noise(p, 1);
  const Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 10; ++i) {
    EXPECT_TRUE(noise.reported(pose).isApprox(pose));
  }
}

}  // namespace
}  // namespace hdr_stereo::sim
