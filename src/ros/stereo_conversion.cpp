#include "hdr_stereo/ros/stereo_conversion.h"

#include <sensor_msgs/PointField.h>
#include <sensor_msgs/image_encodings.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace hdr_stereo_ros {

namespace enc = sensor_msgs::image_encodings;

cv::Mat toMono8(const sensor_msgs::Image& image) {
  int channels = 0;
  if (image.encoding == enc::MONO8) {
    channels = 1;
  } else if (image.encoding == enc::RGB8 || image.encoding == enc::BGR8) {
    channels = 3;
  } else {
    throw ImageError("unsupported image encoding '" + image.encoding +
                     "' (stereo_node takes mono8, rgb8 or bgr8)");
  }
  // Every product in 64 bits: width x channels wraps in the message's uint32
  // (width 1431655766, rgb8), and cv::Mat takes int rows and columns.
  const uint64_t min_step = static_cast<uint64_t>(image.width) * channels;
  constexpr uint64_t kMaxSide = std::numeric_limits<int>::max();
  if (image.width == 0 || image.height == 0 || image.width > kMaxSide || image.height > kMaxSide ||
      image.step < min_step ||
      image.data.size() < static_cast<uint64_t>(image.step) * image.height) {
    std::ostringstream error;
    error << "image " << image.width << "x" << image.height << " " << image.encoding
          << " with step " << image.step << " does not fit its " << image.data.size()
          << " bytes of data";
    throw ImageError(error.str());
  }
  const cv::Mat view(image.height, image.width, CV_8UC(channels),
                     const_cast<uint8_t*>(image.data.data()), image.step);
  if (channels == 1) return view;
  cv::Mat grey;
  cv::cvtColor(view, grey, image.encoding == enc::RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

hdr_stereo::stereo::EyeCalibration toEyeCalibration(const sensor_msgs::CameraInfo& info) {
  hdr_stereo::stereo::EyeCalibration calibration;
  calibration.size = cv::Size(static_cast<int>(info.width), static_cast<int>(info.height));
  for (int i = 0; i < 9; ++i) {
    calibration.K.val[i] = info.K[i];
    calibration.R.val[i] = info.R[i];
  }
  for (int i = 0; i < 12; ++i) calibration.P.val[i] = info.P[i];
  calibration.D = info.D;
  if (!(calibration.D.empty() || calibration.D.size() == 4 || calibration.D.size() == 5 ||
        calibration.D.size() == 8 || calibration.D.size() == 12 || calibration.D.size() == 14)) {
    throw std::invalid_argument("camera_info D has " + std::to_string(info.D.size()) +
                                " coefficients (OpenCV takes 4, 5, 8, 12 or 14)");
  }
  return calibration;
}

cv::Mat correctedDisparity(const cv::Mat& disparity, double principal_point_offset) {
  if (principal_point_offset == 0.0) return disparity;
  cv::Mat corrected;
  // NaN - offset stays NaN.
  cv::subtract(disparity, cv::Scalar(principal_point_offset), corrected);
  return corrected;
}

stereo_msgs::DisparityImage toDisparityImageMsg(const cv::Mat& disparity,
                                                const hdr_stereo::StereoCameraModel& model,
                                                const hdr_stereo::stereo::MatcherParams& params,
                                                const std_msgs::Header& header) {
  CV_Assert(disparity.type() == CV_32FC1);
  stereo_msgs::DisparityImage msg;
  msg.header = header;
  msg.image.header = header;
  msg.image.height = disparity.rows;
  msg.image.width = disparity.cols;
  msg.image.encoding = enc::TYPE_32FC1;
  msg.image.is_bigendian = false;
  msg.image.step = disparity.cols * sizeof(float);
  msg.image.data.resize(static_cast<size_t>(msg.image.step) * disparity.rows);
  const float invalid = static_cast<float>(params.min_disparity - 1);
  for (int y = 0; y < disparity.rows; ++y) {
    const float* in = disparity.ptr<float>(y);
    float* out = reinterpret_cast<float*>(&msg.image.data[static_cast<size_t>(y) * msg.image.step]);
    for (int x = 0; x < disparity.cols; ++x) out[x] = std::isnan(in[x]) ? invalid : in[x];
  }
  msg.f = static_cast<float>(model.fx);
  msg.T = static_cast<float>(model.baseline_m);
  // stereo_image_proc's disparity nodelet: the window where the search fits.
  const int border = params.window_size / 2;
  const int left = params.num_disparities + params.min_disparity + border - 1;
  const int wtf = params.min_disparity >= 0 ? border + params.min_disparity
                                            : std::max(border, -params.min_disparity);
  const int right = disparity.cols - 1 - wtf;
  const int top = border;
  const int bottom = disparity.rows - 1 - border;
  msg.valid_window.x_offset = static_cast<uint32_t>(std::max(left, 0));
  msg.valid_window.y_offset = static_cast<uint32_t>(top);
  msg.valid_window.width = static_cast<uint32_t>(std::max(right - left, 0));
  msg.valid_window.height = static_cast<uint32_t>(std::max(bottom - top, 0));
  msg.min_disparity = static_cast<float>(params.min_disparity);
  msg.max_disparity = static_cast<float>(params.maxDisparity());
  msg.delta_d = params.subpixel ? 1.0f / 16.0f : 1.0f;
  return msg;
}

sensor_msgs::Image toConfidenceImage(const cv::Mat& confidence, const std::string& encoding,
                                     const std_msgs::Header& header) {
  CV_Assert(confidence.type() == CV_32FC1);
  sensor_msgs::Image msg;
  msg.header = header;
  msg.height = confidence.rows;
  msg.width = confidence.cols;
  msg.is_bigendian = false;
  cv::Mat converted;
  if (encoding == enc::TYPE_16UC1) {
    confidence.convertTo(converted, CV_16UC1);  // rounds and saturates
  } else if (encoding == enc::TYPE_32FC1) {
    converted = confidence;
  } else {
    throw std::invalid_argument("confidence encoding must be 32FC1 or 16UC1, not " + encoding);
  }
  msg.encoding = encoding;
  msg.step = static_cast<uint32_t>(converted.cols * converted.elemSize());
  msg.data.resize(static_cast<size_t>(msg.step) * converted.rows);
  for (int y = 0; y < converted.rows; ++y) {
    std::memcpy(&msg.data[static_cast<size_t>(y) * msg.step], converted.ptr(y), msg.step);
  }
  return msg;
}

sensor_msgs::PointCloud2 toPointCloud2(const cv::Mat& points, const cv::Mat& intensity,
                                       const cv::Mat& confidence, const std_msgs::Header& header) {
  CV_Assert(points.type() == CV_32FC3 && intensity.type() == CV_8UC1 &&
            confidence.type() == CV_32FC1 && points.size() == intensity.size() &&
            points.size() == confidence.size());
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  cloud.height = points.rows;
  cloud.width = points.cols;
  const char* names[] = {"x", "y", "z", "intensity", "confidence"};
  for (int i = 0; i < 5; ++i) {
    sensor_msgs::PointField field;
    field.name = names[i];
    field.offset = 4 * i;
    field.datatype = sensor_msgs::PointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.is_bigendian = false;
  cloud.point_step = 20;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.is_dense = false;
  cloud.data.resize(static_cast<size_t>(cloud.row_step) * cloud.height);
  for (int y = 0; y < points.rows; ++y) {
    const cv::Vec3f* p = points.ptr<cv::Vec3f>(y);
    const uint8_t* i = intensity.ptr<uint8_t>(y);
    const float* c = confidence.ptr<float>(y);
    uint8_t* out = &cloud.data[static_cast<size_t>(y) * cloud.row_step];
    for (int x = 0; x < points.cols; ++x, out += cloud.point_step) {
      const float values[5] = {p[x][0], p[x][1], p[x][2], static_cast<float>(i[x]), c[x]};
      std::memcpy(out, values, sizeof(values));
    }
  }
  return cloud;
}

hdr_stereo::DisparityStats toDisparityStatsMsg(const hdr_stereo::stereo::DisparityStatistics& stats,
                                               const std_msgs::Header& header,
                                               const hdr_stereo::ExposureInfo* exposure) {
  hdr_stereo::DisparityStats msg;
  msg.header = header;
  msg.valid_count = stats.valid_count;
  msg.total_count = stats.total_count;
  msg.valid_fraction = stats.valid_fraction;
  msg.mean_confidence = stats.mean_confidence;
  msg.mean_valid_confidence = stats.mean_valid_confidence;
  msg.processing_time_s = stats.processing_time_s;
  msg.has_exposure = exposure != nullptr;
  msg.exposure_setting = exposure ? exposure->effective_setting : 0.0;
  return msg;
}

}  // namespace hdr_stereo_ros
