// libFuzzer target: a pair of sensor_msgs/CameraInfo -> the stereo model
// (fromCameraInfo) and each eye's calibration (toEyeCalibration), then the
// rectification maps built from it and a raw image rectified, as stereo_node
// does with ~rectify. Any input must work or be refused with
// std::invalid_argument. Image sizes stay small: stereo_node only builds maps
// for a camera_info whose size matches a real image that arrived with it.
#include <fuzzer/FuzzedDataProvider.h>
#include <sensor_msgs/CameraInfo.h>

#include <stdexcept>

#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/stereo_conversion.h"
#include "hdr_stereo/stereo/rectification.h"

namespace {

double value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      return in.ConsumeFloatingPoint<double>();  // anything, NaN and inf included
    case 1:
      return in.ConsumeFloatingPointInRange<double>(-1000.0, 1000.0);
    case 2:
      return static_cast<double>(in.ConsumeIntegralInRange<int>(-2, 2));
    default:
      return in.ConsumeFloatingPointInRange<double>(0.0, 1.0);
  }
}

sensor_msgs::CameraInfo info(FuzzedDataProvider& in, uint32_t width, uint32_t height) {
  sensor_msgs::CameraInfo c;
  c.width = width;
  c.height = height;
  for (double& k : c.K) k = value(in);
  for (double& r : c.R) r = value(in);
  for (double& p : c.P) p = value(in);
  c.D.resize(in.ConsumeIntegralInRange<std::size_t>(0, 15));
  for (double& d : c.D) d = value(in);
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  const uint32_t width = in.ConsumeIntegralInRange<uint32_t>(0, 48);
  const uint32_t height = in.ConsumeIntegralInRange<uint32_t>(0, 48);
  const sensor_msgs::CameraInfo left = info(in, width, height);
  const sensor_msgs::CameraInfo right =
      in.ConsumeBool() ? info(in, width, height)
                       : info(in, in.ConsumeIntegral<uint32_t>(), in.ConsumeIntegral<uint32_t>());
  try {
    hdr_stereo_ros::fromCameraInfo(left, right);
  } catch (const std::invalid_argument&) {
  }
  try {
    hdr_stereo::stereo::Rectifier rectifier;
    rectifier.setCalibration(hdr_stereo_ros::toEyeCalibration(left));
    cv::Mat raw(static_cast<int>(height), static_cast<int>(width), CV_8UC1, cv::Scalar(128));
    cv::Mat rectified;
    rectifier.rectify(raw, rectified);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
