// The real libdc1394 seam, where it can be tested without a camera: its
// deinterlacing, its video mode table, the conversion of its own frame
// structure (as dc1394_capture_dequeue hands it over) into the backend's
// image, its colour coding sizes against the Format7 bandwidth arithmetic,
// and the no-camera path on this machine.
#include <dc1394/dc1394.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <utility>
#include <vector>

#include "hdr_stereo/camera/dc1394_bus.h"
#include "hdr_stereo/camera/dc1394_format7.h"
#include "hdr_stereo/camera/dc1394_frame.h"
#include "hdr_stereo/camera/dc1394_stereo_camera.h"

namespace hdr_stereo::camera {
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

// A frame as juju's dequeue fills libdc1394's structure: 16-bit pixels in
// rows with padding, a microsecond timestamp, a data depth. The backend keeps
// the rows' pixels only, the stamp in seconds, and the backlog it reports.
TEST(Libdc1394Frame, DequeuedFrameBecomesTheBackendsImage) {
  const int width = 5, height = 3, stride = 16;  // 10 bytes of pixels, 6 of padding
  std::vector<unsigned char> buffer(stride * height);
  for (size_t i = 0; i < buffer.size(); ++i) buffer[i] = static_cast<unsigned char>(i);
  dc1394video_frame_t frame;
  std::memset(&frame, 0, sizeof(frame));
  frame.image = buffer.data();
  frame.size[0] = width;
  frame.size[1] = height;
  frame.color_coding = DC1394_COLOR_CODING_MONO16;
  frame.data_depth = 12;
  frame.stride = stride;
  frame.timestamp = 1234567890123456ULL;
  frame.frames_behind = 3;
  Dc1394Image image;
  libdc1394FrameToImage(frame, &image);
  EXPECT_EQ(image.coding, "mono16");
  EXPECT_EQ(image.data_depth, 12);
  EXPECT_DOUBLE_EQ(image.stamp_s, 1234567890.123456);
  EXPECT_EQ(image.frames_behind, 3);
  ASSERT_EQ(image.bytes.type(), CV_8UC2);
  ASSERT_EQ(image.bytes.size(), cv::Size(width, height));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      EXPECT_EQ(image.bytes.at<cv::Vec2b>(r, c)[0], r * stride + 2 * c);
      EXPECT_EQ(image.bytes.at<cv::Vec2b>(r, c)[1], r * stride + 2 * c + 1);
    }
  }
  buffer.assign(buffer.size(), 0);  // the ring's buffer goes back: the image is a copy
  EXPECT_EQ(image.bytes.at<cv::Vec2b>(2, 4)[1], 2 * stride + 9);
  frame.color_coding = DC1394_COLOR_CODING_RGB8;
  libdc1394FrameToImage(frame, &image);
  EXPECT_TRUE(image.bytes.empty());
  EXPECT_EQ(image.coding, "rgb8");
}

// The Format7 packet arithmetic's bytes per pixel are libdc1394's: the codings
// the backend takes are 8 or 16 bits in dc1394_get_color_coding_bit_size, and
// a 640x480 mono8 frame at 25 Hz gives the packet the pair test books.
TEST(Libdc1394Format7, CodingSizesAndPacketArithmeticAgreeWithLibdc1394) {
  const std::pair<dc1394color_coding_t, uint32_t> codings[] = {{DC1394_COLOR_CODING_MONO8, 8},
                                                               {DC1394_COLOR_CODING_RAW8, 8},
                                                               {DC1394_COLOR_CODING_MONO16, 16},
                                                               {DC1394_COLOR_CODING_RAW16, 16}};
  for (const auto& [coding, bits] : codings) {
    uint32_t size = 0;
    ASSERT_EQ(dc1394_get_color_coding_bit_size(coding, &size), DC1394_SUCCESS);
    EXPECT_EQ(size, bits);
  }
  uint32_t bits = 0;
  ASSERT_EQ(dc1394_get_color_coding_bit_size(DC1394_COLOR_CODING_MONO8, &bits), DC1394_SUCCESS);
  Dc1394PacketParameters camera;
  camera.unit_bytes = 8;
  camera.max_bytes = 4096;
  camera.frame_bytes = 640L * 480 * bits / 8;
  Dc1394PacketPlan plan;
  std::string error;
  ASSERT_TRUE(planDc1394Packets(camera, 25.0, 0, 2, 400, &plan, &error)) << error;
  EXPECT_EQ(plan.packet_bytes, 968);
  // dc1394_video_get_bandwidth_usage (video.h): four units a quadlet at S400,
  // three header quadlets added.
  EXPECT_EQ(plan.units_per_camera, (968 / 4 + 3) * 4);
  EXPECT_EQ(dc1394BandwidthUnits(968, 800), (968 / 4 + 3) * 2);
  EXPECT_EQ(dc1394BandwidthUnits(968, 100), (968 / 4 + 3) * 16);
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
}  // namespace hdr_stereo::camera
