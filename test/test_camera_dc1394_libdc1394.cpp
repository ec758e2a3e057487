// The real libdc1394 seam, where it can be tested without a camera: its
// deinterlacing, its video mode table, and the no-camera path on this machine.
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_frame.h"
#include "hdr_stereo/camera/dc1394_stereo_camera.h"

namespace hdr_stereo {
namespace camera {
namespace {

TEST(Libdc1394Deinterlace, FirstByteOfEachPixelGoesToTheTopHalf) {
  cv::Mat interleaved(3, 4, CV_8UC2);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      interleaved.at<cv::Vec2b>(r, c) =
          cv::Vec2b(static_cast<uint8_t>(10 * r + c), static_cast<uint8_t>(100 + 10 * r + c));
    }
  }
  cv::Mat stacked;
  const Dc1394Result result = deinterlaceDc1394Stereo(interleaved, &stacked);
  ASSERT_TRUE(result.ok()) << result.call << ": " << result.text;
  ASSERT_EQ(stacked.type(), CV_8UC1);
  ASSERT_EQ(stacked.cols, 4);
  ASSERT_EQ(stacked.rows, 6);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(stacked.at<uint8_t>(r, c), 10 * r + c) << r << "," << c;
      EXPECT_EQ(stacked.at<uint8_t>(r + 3, c), 100 + 10 * r + c) << r << "," << c;
    }
  }
}

// The backend splits interleaved frames itself (so that the fake bus tests
// it); libdc1394's own deinterlacing is the oracle, on random bytes.
TEST(Libdc1394Deinterlace, BackendSplitEqualsLibdc1394sOnBigEndianFrames) {
  cv::Mat interleaved(37, 53, CV_8UC2);
  cv::randu(interleaved, cv::Scalar::all(0), cv::Scalar::all(256));
  cv::Mat stacked;
  const Dc1394Result result = deinterlaceDc1394Stereo(interleaved, &stacked);
  ASSERT_TRUE(result.ok()) << result.call << ": " << result.text;
  Dc1394Image frame;
  frame.bytes = interleaved;
  frame.coding = "mono16";
  frame.data_depth = 16;
  cv::Mat high, low;
  std::string error;
  ASSERT_TRUE(splitDc1394Stereo(frame, Dc1394PixelFormat(), &high, &low, &error)) << error;
  EXPECT_EQ(cv::countNonZero(high != stacked.rowRange(0, 37)), 0);
  EXPECT_EQ(cv::countNonZero(low != stacked.rowRange(37, 74)), 0);
}

TEST(Libdc1394Deinterlace, RejectsFramesThatAreNot16Bit) {
  cv::Mat stacked;
  const Dc1394Result result = deinterlaceDc1394Stereo(cv::Mat(4, 4, CV_8UC1), &stacked);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.call, "dc1394_deinterlace_stereo_frames");
}

TEST(Libdc1394VideoModes, EveryAcceptedNameMapsToALibdc1394Mode) {
  for (const std::string& mode : dc1394VideoModeNames()) {
    EXPECT_TRUE(libdc1394KnowsVideoMode(mode)) << mode;
  }
  EXPECT_FALSE(libdc1394KnowsVideoMode("640x480_rgb8"));
}

// This machine has no FireWire bus: the real backend must say what it looked
// for, not crash, and retry no more than once per retry period.
TEST(Libdc1394NoDevice, GrabReportsTheMissingCamerasAndRetries) {
  Dc1394Options options;
  options.left_guid = "00b09d0100a1b2c3";
  options.right_guid = "0x00b09d0100a1b2c4";
  options.retry_period_s = 0.2;
  auto camera = makeDc1394StereoCamera(options);
  StereoFrame frame;
  std::string error;
  ASSERT_FALSE(camera->grab(&frame, &error));
  std::cout << "grab error: " << error << "\n";
  if (error.find("no FireWire bus") == std::string::npos) {
    EXPECT_NE(error.find("no IIDC camera found on the FireWire bus"), std::string::npos) << error;
  }
  EXPECT_NE(error.find("0x00b09d0100a1b2c3 (left)"), std::string::npos) << error;
  EXPECT_NE(error.find("0x00b09d0100a1b2c4 (right)"), std::string::npos) << error;
  EXPECT_NE(error.find("retrying every 0.2 s"), std::string::npos) << error;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(camera->grab(&frame, &error));  // not due: waits instead of spinning
  EXPECT_GE(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.02);
  EXPECT_TRUE(frame.left.empty());
}

}  // namespace
}  // namespace camera
}  // namespace hdr_stereo
