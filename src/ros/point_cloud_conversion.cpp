#include "hdr_stereo/ros/point_cloud_conversion.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cstring>
#include <stdexcept>

namespace hdr_stereo_ros {

namespace {

const sensor_msgs::PointField& field(const sensor_msgs::PointCloud2& msg, const std::string& name) {
  for (const auto& f : msg.fields) {
    if (f.name == name) return f;
  }
  throw std::invalid_argument("PointCloud2 has no field '" + name + "'");
}

template <typename T>
T read(const std::uint8_t* data) {
  T value;
  std::memcpy(&value, data, sizeof(T));
  return value;
}

}  // namespace

hdr_stereo::mapping::PointCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg) {
  const sensor_msgs::PointField* xyz[3] = {&field(msg, "x"), &field(msg, "y"), &field(msg, "z")};
  const std::uint8_t type = xyz[0]->datatype;
  if ((type != sensor_msgs::PointField::FLOAT32 && type != sensor_msgs::PointField::FLOAT64) ||
      xyz[1]->datatype != type || xyz[2]->datatype != type) {
    throw std::invalid_argument("PointCloud2 x, y, z must all be FLOAT32 or all FLOAT64");
  }
  if (msg.is_bigendian) throw std::invalid_argument("big-endian PointCloud2 is not supported");
  const std::size_t size = type == sensor_msgs::PointField::FLOAT32 ? 4 : 8;
  for (const auto* f : xyz) {
    if (f->offset + size > msg.point_step) {
      throw std::invalid_argument("PointCloud2 field '" + f->name + "' lies beyond point_step");
    }
  }
  const std::size_t points = static_cast<std::size_t>(msg.width) * msg.height;
  if (msg.row_step < static_cast<std::size_t>(msg.width) * msg.point_step ||
      msg.data.size() < static_cast<std::size_t>(msg.height) * msg.row_step) {
    throw std::invalid_argument("PointCloud2 data is shorter than width, height and steps say");
  }
  hdr_stereo::mapping::PointCloud cloud;
  // Nothing to read (and no loop over 2^32 empty rows).
  if (points == 0) return cloud;
  cloud.reserve(points);
  for (std::uint32_t row = 0; row < msg.height; ++row) {
    const std::uint8_t* p = msg.data.data() + static_cast<std::size_t>(row) * msg.row_step;
    for (std::uint32_t col = 0; col < msg.width; ++col, p += msg.point_step) {
      if (size == 4) {
        cloud.emplace_back(read<float>(p + xyz[0]->offset), read<float>(p + xyz[1]->offset),
                           read<float>(p + xyz[2]->offset));
      } else {
        cloud.emplace_back(static_cast<float>(read<double>(p + xyz[0]->offset)),
                           static_cast<float>(read<double>(p + xyz[1]->offset)),
                           static_cast<float>(read<double>(p + xyz[2]->offset)));
      }
    }
  }
  return cloud;
}

hdr_stereo::mapping::CloudUncertainty uncertaintyFromPointCloud2(
    const sensor_msgs::PointCloud2& msg) {
  const sensor_msgs::PointField* fields[2] = {nullptr, nullptr};
  for (const auto& f : msg.fields) {
    if (f.name == kRangeSigmaField) fields[0] = &f;
    if (f.name == kFootprintField) fields[1] = &f;
  }
  hdr_stereo::mapping::CloudUncertainty uncertainty;
  for (const auto* f : fields) {
    if (f == nullptr || f->datatype != sensor_msgs::PointField::FLOAT32 ||
        static_cast<std::size_t>(f->offset) + 4 > msg.point_step) {
      return uncertainty;
    }
  }
  const std::size_t points = static_cast<std::size_t>(msg.width) * msg.height;
  if (points == 0 || msg.is_bigendian ||
      msg.row_step < static_cast<std::size_t>(msg.width) * msg.point_step ||
      msg.data.size() < static_cast<std::size_t>(msg.height) * msg.row_step) {
    return uncertainty;
  }
  uncertainty.reserve(points);
  for (std::uint32_t row = 0; row < msg.height; ++row) {
    const std::uint8_t* p = msg.data.data() + static_cast<std::size_t>(row) * msg.row_step;
    for (std::uint32_t col = 0; col < msg.width; ++col, p += msg.point_step) {
      uncertainty.push_back(
          {read<float>(p + fields[0]->offset), read<float>(p + fields[1]->offset)});
    }
  }
  return uncertainty;
}

sensor_msgs::PointCloud2 toPointCloud2(const std::vector<Eigen::Vector3f>& points,
                                       const std::string& frame_id, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(points.size());
  msg.is_dense = true;
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x");
  sensor_msgs::PointCloud2Iterator<float> y(msg, "y");
  sensor_msgs::PointCloud2Iterator<float> z(msg, "z");
  for (const Eigen::Vector3f& p : points) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x;
    ++y;
    ++z;
  }
  return msg;
}

sensor_msgs::PointCloud2 toStereoPointCloud2(
    const cv::Mat& points, const cv::Mat& intensity, const cv::Mat* confidence,
    const std_msgs::Header& header, const hdr_stereo::mapping::CloudUncertainty* uncertainty) {
  CV_Assert(points.type() == CV_32FC3 && intensity.type() == CV_8UC1 &&
            points.size() == intensity.size());
  CV_Assert(!confidence || (confidence->type() == CV_32FC1 && confidence->size() == points.size()));
  CV_Assert(!uncertainty || uncertainty->size() == points.total());
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  // The layout PointCloud2Modifier gives stereo_image_proc for "xyz", "rgb".
  constexpr std::uint32_t kRgbOffset = 16;
  constexpr std::uint32_t kConfidenceOffset = 20;
  constexpr std::uint32_t kRangeSigmaOffset = 24;
  constexpr std::uint32_t kFootprintOffset = 28;
  constexpr std::uint32_t kPointStep = 32;
  const auto add = [&cloud](const char* name, std::uint32_t offset) {
    sensor_msgs::PointField field;
    field.name = name;
    field.offset = offset;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  };
  add("x", 0);
  add("y", 4);
  add("z", 8);
  add("rgb", kRgbOffset);
  if (confidence) add("confidence", kConfidenceOffset);
  if (uncertainty) {
    add(kRangeSigmaField, kRangeSigmaOffset);
    add(kFootprintField, kFootprintOffset);
  }
  cloud.height = static_cast<std::uint32_t>(points.rows);
  cloud.width = static_cast<std::uint32_t>(points.cols);
  cloud.is_bigendian = false;
  cloud.point_step = kPointStep;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.assign(static_cast<std::size_t>(cloud.row_step) * cloud.height, 0);
  for (int y = 0; y < points.rows; ++y) {
    const cv::Vec3f* p = points.ptr<cv::Vec3f>(y);
    const std::uint8_t* grey = intensity.ptr<std::uint8_t>(y);
    const float* c = confidence ? confidence->ptr<float>(y) : nullptr;
    std::uint8_t* out = &cloud.data[static_cast<std::size_t>(y) * cloud.row_step];
    for (int x = 0; x < points.cols; ++x, out += kPointStep) {
      std::memcpy(out, &p[x][0], 3 * sizeof(float));
      const std::uint32_t g = grey[x];
      const std::uint32_t rgb = (g << 16) | (g << 8) | g;
      std::memcpy(out + kRgbOffset, &rgb, sizeof(rgb));
      if (c) std::memcpy(out + kConfidenceOffset, &c[x], sizeof(float));
      if (uncertainty) {
        const auto& u = (*uncertainty)[static_cast<std::size_t>(y) * points.cols + x];
        std::memcpy(out + kRangeSigmaOffset, &u.range_sigma_m, sizeof(float));
        std::memcpy(out + kFootprintOffset, &u.footprint_m, sizeof(float));
      }
    }
  }
  return cloud;
}

}  // namespace hdr_stereo_ros
