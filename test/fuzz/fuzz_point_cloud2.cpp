// libFuzzer target: sensor_msgs/PointCloud2 -> the mapper's points
// (hdr_stereo_ros::fromPointCloud2), with hostile fields, steps and sizes. Any
// input must convert or be refused with std::invalid_argument.
#include <fuzzer/FuzzedDataProvider.h>
#include <sensor_msgs/PointCloud2.h>

#include <stdexcept>

#include "hdr_stereo/ros/point_cloud_conversion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  sensor_msgs::PointCloud2 cloud;
  const int fields = in.ConsumeIntegralInRange<int>(0, 6);
  static const char* names[] = {"x", "y", "z", "intensity", "rgb", ""};
  for (int i = 0; i < fields; ++i) {
    sensor_msgs::PointField field;
    field.name = names[in.ConsumeIntegralInRange<int>(0, 5)];
    field.offset = in.ConsumeBool() ? in.ConsumeIntegral<uint32_t>()
                                    : in.ConsumeIntegralInRange<uint32_t>(0, 32);
    field.datatype = in.ConsumeIntegralInRange<uint8_t>(0, 9);
    field.count = in.ConsumeIntegralInRange<uint32_t>(0, 2);
    cloud.fields.push_back(field);
  }
  const bool any_size = in.ConsumeBool();
  cloud.width =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 16);
  cloud.height =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 16);
  cloud.point_step =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 40);
  cloud.row_step =
      any_size ? in.ConsumeIntegral<uint32_t>() : in.ConsumeIntegralInRange<uint32_t>(0, 640);
  cloud.is_bigendian = in.ConsumeBool();
  const std::string bytes = in.ConsumeRemainingBytesAsString();
  cloud.data.assign(bytes.begin(), bytes.end());
  try {
    const auto points = hdr_stereo_ros::fromPointCloud2(cloud);
    if (points.size() != static_cast<std::size_t>(cloud.width) * cloud.height) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
