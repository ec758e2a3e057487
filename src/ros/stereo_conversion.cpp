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
  std::ostringstream error;
  error << "image " << image.width << "x" << image.height << " " << image.encoding << ": ";
  if (image.width == 0 || image.height == 0 || image.width > kMaxSide || image.height > kMaxSide) {
    error << "each side must be in [1, " << kMaxSide << "]";
    throw ImageError(error.str());
  }
  if (image.step < min_step) {
    error << "step " << image.step << " is smaller than width x " << channels
          << " channel(s) = " << min_step << " bytes";
    throw ImageError(error.str());
  }
  if (image.data.size() < static_cast<uint64_t>(image.step) * image.height) {
    error << "step " << image.step << " x height " << image.height << " = "
          << static_cast<uint64_t>(image.step) * image.height << " bytes do not fit its "
          << image.data.size() << " bytes of data";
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
  // The rectification maps are made at full resolution from K, D, R, P: a
  // binned or ROI image would be rectified with the wrong pixels.
  if (info.binning_x > 1 || info.binning_y > 1) {
    throw std::invalid_argument(
        "camera_info binning_x = " + std::to_string(info.binning_x) +
        ", binning_y = " + std::to_string(info.binning_y) +
        ": ~rectify takes unbinned images only (rectify binned ones upstream)");
  }
  const auto& roi = info.roi;
  if (!(roi.x_offset == 0 && roi.y_offset == 0 &&
        ((roi.width == 0 && roi.height == 0) ||
         (roi.width == info.width && roi.height == info.height)))) {
    throw std::invalid_argument("camera_info roi " + std::to_string(roi.width) + "x" +
                                std::to_string(roi.height) + " at " + std::to_string(roi.x_offset) +
                                ", " + std::to_string(roi.y_offset) +
                                ": ~rectify takes full images only (rectify ROIs upstream)");
  }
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

cv::Rect matchedWindow(const hdr_stereo::stereo::MatcherParams& params, cv::Size size) {
  // The columns and rows the SAD kernel matches (src/stereo/sad_kernel.cpp,
  // matchRowBand: match_begin .. full_end, half .. rows - half); the test
  // MatchedWindow.HoldsEveryValidPixel holds the two together.
  const int half = params.window_size / 2;
  const int count = params.num_disparities;
  const int full_begin = std::max(half, params.min_disparity + count - 1 + half);
  const int full_end = std::min(size.width - half, size.width - half + params.min_disparity);
  const int begin = params.border_search
                        ? std::min(full_begin, std::max(half, params.min_disparity + half - 1 +
                                                                  params.min_border_disparities))
                        : full_begin;
  const int x = std::min(begin, size.width);
  const int y = std::min(half, size.height);
  return cv::Rect(x, y, std::max(full_end - x, 0), std::max(size.height - 2 * half, 0));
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
  const cv::Rect window = matchedWindow(params, disparity.size());
  msg.valid_window.x_offset = static_cast<uint32_t>(window.x);
  msg.valid_window.y_offset = static_cast<uint32_t>(window.y);
  msg.valid_window.width = static_cast<uint32_t>(window.width);
  msg.valid_window.height = static_cast<uint32_t>(window.height);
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
  msg.exposure_transition = exposure ? exposure->transition : 0;
  return msg;
}

}  // namespace hdr_stereo_ros
