#include "hdr_stereo/ros/camera_info_conversion.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo_ros {

sensor_msgs::CameraInfo toCameraInfo(const hdr_stereo::StereoCameraModel& model, Eye eye,
                                     const std::string& frame_id) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frame_id;
  info.width = model.width;
  info.height = model.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {model.fx, 0.0, model.cx, 0.0, model.fy, model.cy, 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  const double tx = eye == Eye::kRight ? -model.fx * model.baseline_m : 0.0;
  info.P = {model.fx, 0.0, model.cx, tx, 0.0, model.fy, model.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

namespace {

std::uint32_t binningOf(std::uint32_t binning) {
  return binning == 0 ? 1 : binning;
}

bool hasRoi(const sensor_msgs::CameraInfo& info) {
  const auto& roi = info.roi;
  return !(roi.x_offset == 0 && roi.y_offset == 0 && roi.width == 0 && roi.height == 0) &&
         !(roi.x_offset == 0 && roi.y_offset == 0 && roi.width == info.width &&
           roi.height == info.height);
}

// The ROI's offset and size in full-resolution pixels (the whole image when none).
void roiOf(const sensor_msgs::CameraInfo& info, double* x, double* y, std::uint32_t* width,
           std::uint32_t* height) {
  const bool roi = hasRoi(info);
  *x = roi ? info.roi.x_offset : 0.0;
  *y = roi ? info.roi.y_offset : 0.0;
  *width = roi ? info.roi.width : info.width;
  *height = roi ? info.roi.height : info.height;
}

}  // namespace

std::pair<std::uint32_t, std::uint32_t> imageSizeOf(const sensor_msgs::CameraInfo& info) {
  double x, y;
  std::uint32_t width, height;
  roiOf(info, &x, &y, &width, &height);
  return {width / binningOf(info.binning_x), height / binningOf(info.binning_y)};
}

std::string cameraInfoSizeNote(const sensor_msgs::CameraInfo& info) {
  const bool roi = hasRoi(info);
  const bool binned = binningOf(info.binning_x) > 1 || binningOf(info.binning_y) > 1;
  if (!roi && !binned) return "";
  std::ostringstream note;
  note << " (";
  if (roi) {
    note << "roi " << info.roi.width << "x" << info.roi.height << " at " << info.roi.x_offset
         << ", " << info.roi.y_offset << (binned ? ", " : "");
  }
  if (binned) note << "binning " << binningOf(info.binning_x) << "x" << binningOf(info.binning_y);
  note << ")";
  return note.str();
}

double principalPointOffset(const sensor_msgs::CameraInfo& left,
                            const sensor_msgs::CameraInfo& right) {
  double lx, rx, y;
  std::uint32_t w, h;
  roiOf(left, &lx, &y, &w, &h);
  roiOf(right, &rx, &y, &w, &h);
  return ((left.P[2] - lx) - (right.P[2] - rx)) / binningOf(left.binning_x);
}

hdr_stereo::StereoCameraModel fromCameraInfo(const sensor_msgs::CameraInfo& left,
                                             const sensor_msgs::CameraInfo& right) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("inconsistent stereo camera_info: " + what);
  };
  constexpr std::uint32_t kMaxSide = std::numeric_limits<int>::max();
  for (const auto* info : {&left, &right}) {
    const char* eye = info == &left ? "left" : "right";
    if (info->width == 0 || info->height == 0 || info->width > kMaxSide ||
        info->height > kMaxSide) {
      std::ostringstream what;
      what << eye << " is " << info->width << "x" << info->height << " (each side must be in [1, "
           << kMaxSide << "])";
      fail(what.str());
    }
    if (hasRoi(*info) && (info->roi.width == 0 || info->roi.height == 0 ||
                          std::uint64_t{info->roi.x_offset} + info->roi.width > info->width ||
                          std::uint64_t{info->roi.y_offset} + info->roi.height > info->height)) {
      std::ostringstream what;
      what << eye << " roi " << info->roi.width << "x" << info->roi.height << " at "
           << info->roi.x_offset << ", " << info->roi.y_offset << " does not lie within its "
           << info->width << "x" << info->height;
      fail(what.str());
    }
  }
  if (binningOf(left.binning_x) != binningOf(right.binning_x) ||
      binningOf(left.binning_y) != binningOf(right.binning_y)) {
    std::ostringstream what;
    what << "left binning is " << binningOf(left.binning_x) << "x" << binningOf(left.binning_y)
         << ", right binning is " << binningOf(right.binning_x) << "x"
         << binningOf(right.binning_y);
    fail(what.str());
  }
  const auto [width, height] = imageSizeOf(left);
  const auto right_size = imageSizeOf(right);
  if (left.width != right.width || left.height != right.height ||
      std::make_pair(width, height) != right_size) {
    std::ostringstream what;
    what << "left is " << left.width << "x" << left.height << cameraInfoSizeNote(left)
         << ", right is " << right.width << "x" << right.height << cameraInfoSizeNote(right);
    fail(what.str());
  }
  if (width == 0 || height == 0) {
    fail("the binning leaves no pixel of the image" + cameraInfoSizeNote(left));
  }
  const double fx = left.P[0];
  if (!(fx > 0.0) || std::abs(right.P[0] - fx) > 1e-6 * fx) {
    fail("left and right P[0] (fx) must be equal and positive (rectified pair)");
  }
  double x, y;
  std::uint32_t roi_width, roi_height;
  roiOf(left, &x, &y, &roi_width, &roi_height);
  const double bx = binningOf(left.binning_x), by = binningOf(left.binning_y);
  hdr_stereo::StereoCameraModel model;
  model.width = static_cast<int>(width);
  model.height = static_cast<int>(height);
  model.fx = fx / bx;
  model.fy = left.P[5] / by;
  model.cx = (left.P[2] - x) / bx;
  model.cy = (left.P[6] - y) / by;
  // Tx of the right eye relative to the left one (binning divides fx and Tx alike).
  model.baseline_m = -(right.P[3] - left.P[3]) / fx;
  const std::string error = model.validate();
  if (!error.empty()) {
    const bool baseline = !(std::isfinite(model.baseline_m) && model.baseline_m > 0.0) &&
                          error.rfind("baseline", 0) == 0;
    fail(error + (baseline ? " (baseline from right P[3] = -fx * baseline)" : ""));
  }
  return model;
}

}  // namespace hdr_stereo_ros
