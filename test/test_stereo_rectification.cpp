// Rectification of raw images from K, D, R, P: an undistorted, unrotated eye
// is left as it is; a shifted principal point moves the image; bad calibrations
// and sizes are rejected.
#include <gtest/gtest.h>

#include <cmath>

#include "hdr_stereo/stereo/rectification.h"

namespace hdr_stereo::stereo {
namespace {

EyeCalibration identity(int width, int height) {
  EyeCalibration c;
  c.size = cv::Size(width, height);
  c.K = cv::Matx33d(500, 0, width / 2.0, 0, 500, height / 2.0, 0, 0, 1);
  c.D = {0, 0, 0, 0, 0};
  c.R = cv::Matx33d::eye();
  c.P = cv::Matx34d(500, 0, width / 2.0, 0, 0, 500, height / 2.0, 0, 0, 0, 1, 0);
  return c;
}

TEST(Rectifier, IdentityCalibrationKeepsTheImage) {
  cv::Mat raw(60, 80, CV_8UC1);
  cv::randu(raw, 0, 256);
  Rectifier rectifier;
  rectifier.setCalibration(identity(80, 60));
  cv::Mat rectified;
  rectifier.rectify(raw, rectified);
  ASSERT_EQ(rectified.size(), raw.size());
  EXPECT_EQ(cv::countNonZero(rectified != raw), 0);
}

TEST(Rectifier, ShiftedPrincipalPointShiftsTheImage) {
  cv::Mat raw(60, 80, CV_8UC1);
  cv::randu(raw, 0, 256);
  EyeCalibration c = identity(80, 60);
  c.P(0, 2) += 3.0;  // rectified principal point 3 px to the right
  Rectifier rectifier;
  rectifier.setCalibration(c);
  cv::Mat rectified;
  rectifier.rectify(raw, rectified);
  EXPECT_EQ(rectified.at<uint8_t>(30, 43), raw.at<uint8_t>(30, 40));
}

TEST(Rectifier, RejectsBadCalibrationAndSizes) {
  Rectifier rectifier;
  EyeCalibration c = identity(80, 60);
  c.K(0, 0) = std::nan("");
  EXPECT_THROW(rectifier.setCalibration(c), std::invalid_argument);
  c = identity(80, 60);
  c.D[1] = INFINITY;
  EXPECT_THROW(rectifier.setCalibration(c), std::invalid_argument);
  cv::Mat out;
  EXPECT_THROW(rectifier.rectify(cv::Mat(60, 80, CV_8UC1), out), std::invalid_argument);
  rectifier.setCalibration(identity(80, 60));
  EXPECT_THROW(rectifier.rectify(cv::Mat(60, 81, CV_8UC1), out), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::stereo
