// Dc1394Options::validate and the GUID text form: bad parameters are rejected
// at start, naming the parameter and what it allows.
#include <gtest/gtest.h>

#include "hdr_stereo/camera/dc1394_options.h"

namespace hdr_stereo::camera {
namespace {

Dc1394Options twoCameras() {
  Dc1394Options options;
  options.left_guid = "00b09d0100a1b2c3";
  options.right_guid = "00b09d0100a1b2c4";
  return options;
}

Dc1394Options interleavedDevice() {
  Dc1394Options options;
  options.guid = "0x00b09d0100c0ffee";
  options.interleaved = true;
  options.video_mode = "640x480_mono16";
  return options;
}

void expectRejected(const Dc1394Options& options, const std::string& names) {
  const std::string error = options.validate();
  EXPECT_NE(error.find(names), std::string::npos) << "error: '" << error << "'";
}

TEST(Dc1394Options, DefaultsWithTwoGuidsAndAnInterleavedDeviceAreValid) {
  EXPECT_EQ(twoCameras().validate(), "");
  EXPECT_EQ(interleavedDevice().validate(), "");
}

TEST(Dc1394Options, GuidsMustBeHexAndNameDifferentCameras) {
  auto options = twoCameras();
  options.left_guid = "camera-left";
  expectRejected(options, "left_guid 'camera-left'");
  options = twoCameras();
  options.right_guid = "";
  expectRejected(options, "right_guid ''");
  options = twoCameras();
  options.right_guid = "0x00B09D0100A1B2C3";  // same camera as the left, other spelling
  expectRejected(options, "same camera");
  options = twoCameras();
  options.guid = "00b09d0100a1b2c5";
  expectRejected(options, "interleaved = true");
  options = interleavedDevice();
  options.left_guid = "00b09d0100a1b2c3";
  expectRejected(options, "left_guid and right_guid must be empty");
}

TEST(Dc1394Options, VideoModeAndFrameRateAreIidcOnes) {
  auto options = twoCameras();
  options.video_mode = "640x480_rgb8";
  expectRejected(options, "video_mode '640x480_rgb8' is not one of: 640x480_mono8");
  options = twoCameras();
  options.frame_rate = 25.0;
  expectRejected(options, "frame_rate 25 Hz is not an IIDC rate");
  options.video_mode = "format7_mode0";
  EXPECT_EQ(options.validate(), "");  // Format7 takes any rate in (0, 240]
  options.frame_rate = 300.0;
  expectRejected(options, "frame_rate 300 Hz is outside (0, 240]");
  options.frame_rate = 25.0;
  options.format7_color_coding = "yuv422";
  expectRejected(options, "format7_color_coding 'yuv422'");
  options.format7_color_coding = "mono8";
  options.format7_roi.width = -8;
  expectRejected(options, "format7_roi");
  options.format7_roi.width = 0;
  options.format7_packet_size = 8192;  // S800's largest payload
  EXPECT_EQ(options.validate(), "");
  options.format7_packet_size = 8200;
  expectRejected(options, "format7_packet_size 8200 is outside [0, 8192] bytes (0: auto");
  options.format7_packet_size = -4;
  expectRejected(options, "format7_packet_size -4 is outside [0, 8192] bytes");
}

TEST(Dc1394Options, InterleavedStereoNeedsSixteenBitPixels) {
  auto options = interleavedDevice();
  options.video_mode = "640x480_mono8";
  expectRejected(options, "interleaved stereo needs 16-bit pixels");
  options.video_mode = "format7_mode3";
  options.format7_color_coding = "mono8";
  expectRejected(options, "format7_color_coding 'mono8'");
  options.format7_color_coding = "raw16";
  EXPECT_EQ(options.validate(), "");
  options.video_mode = "640x480_yuv422";  // a stereo head's 16-bit YUV422 stream
  EXPECT_EQ(options.validate(), "");
}

TEST(Dc1394Options, ColourModesOnlyCarryInterleavedStereo) {
  auto options = twoCameras();
  options.video_mode = "640x480_yuv422";
  expectRejected(options, "usable only for interleaved stereo");
}

TEST(Dc1394Options, RetryFailureAndDelayLimitsAreChecked) {
  auto options = twoCameras();
  options.retry_period_s = 0.01;
  expectRejected(options, "retry_period_s 0.01 is outside [0.1, 60] s");
  options = twoCameras();
  options.max_consecutive_failures = 0;
  expectRejected(options, "max_consecutive_failures 0 is outside [1, 1000]");
  options = twoCameras();
  options.shutter_delay_frames = 31;
  expectRejected(options, "shutter_delay_frames 31 is outside [0, 30] frames");
  options = twoCameras();
  options.gain_delay_frames = -1;
  expectRejected(options, "gain_delay_frames -1 is outside [0, 30] frames");
  options = twoCameras();
  options.trigger_source = 4;
  expectRejected(options, "trigger_source 4 is outside [0, 3]");
  options = twoCameras();
  options.bayer_pattern = "rgbg";
  expectRejected(options, "bayer_pattern 'rgbg' is not one of: auto, none, rggb");
  options = twoCameras();
  options.iso_speed = 300;
  expectRejected(options, "iso_speed 300");
  options = twoCameras();
  options.dma_buffers = 0;
  expectRejected(options, "dma_buffers 0");
  options = twoCameras();
  options.raw_gain_max_db = options.raw_gain_min_db;
  expectRejected(options, "raw gain range");
  options = twoCameras();
  options.raw_shutter_max_s = options.raw_shutter_min_s / 2;
  expectRejected(options, "raw_shutter_max_s");
}

TEST(Dc1394Guid, ParsesWithOrWithoutPrefixAndLeadingZeros) {
  EXPECT_EQ(parseDc1394Guid("0x00b09d0100a1b2c3"), 0x00b09d0100a1b2c3ULL);
  EXPECT_EQ(parseDc1394Guid("00B09D0100A1B2C3"), 0x00b09d0100a1b2c3ULL);
  EXPECT_EQ(parseDc1394Guid("b09d0100a1b2c3"), 0x00b09d0100a1b2c3ULL);
  EXPECT_FALSE(parseDc1394Guid(""));
  EXPECT_FALSE(parseDc1394Guid("0x"));
  EXPECT_FALSE(parseDc1394Guid("00b09d0100a1b2c3f"));  // 17 digits
  EXPECT_FALSE(parseDc1394Guid("00b09d01g0a1b2c3"));
  EXPECT_EQ(formatDc1394Guid(0xb09d0100a1b2c3ULL), "0x00b09d0100a1b2c3");
  EXPECT_EQ(parseDc1394Guid(formatDc1394Guid(0xffffffffffffffffULL)), 0xffffffffffffffffULL);
}

}  // namespace
}  // namespace hdr_stereo::camera
