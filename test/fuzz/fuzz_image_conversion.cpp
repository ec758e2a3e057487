// libFuzzer target: sensor_msgs/Image -> the matcher's grey input
// (hdr_stereo_ros::toMono8), with every header field hostile. Any input must
// convert or be refused with an ImageError.
#include <fuzzer/FuzzedDataProvider.h>
#include <sensor_msgs/Image.h>

#include "hdr_stereo/ros/stereo_conversion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  sensor_msgs::Image image;
  static const char* encodings[] = {"mono8", "rgb8", "bgr8", "mono16", "bgra8", "32FC1", ""};
  image.encoding = encodings[in.ConsumeIntegralInRange<int>(0, 6)];
  // Small sizes most of the time (they reach the conversion), any size otherwise.
  const bool any_size = in.ConsumeBool();
  image.width =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 64);
  image.height =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 64);
  image.step =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 256);
  image.is_bigendian = in.ConsumeBool();
  const std::string bytes = in.ConsumeRemainingBytesAsString();
  image.data.assign(bytes.begin(), bytes.end());
  try {
    const cv::Mat grey = hdr_stereo_ros::toMono8(image);
    if (grey.type() != CV_8UC1 || grey.cols != static_cast<int>(image.width) ||
        grey.rows != static_cast<int>(image.height)) {
      __builtin_trap();
    }
  } catch (const hdr_stereo_ros::ImageError&) {
  }
  return 0;
}
