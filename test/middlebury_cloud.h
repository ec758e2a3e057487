#pragma once

// Realistic stereo clouds for the mapper's tests and benchmark: real Middlebury
// ground-truth disparity, resized to the reference rig's 640x480 (or another
// size of the same optics, e.g. a Bumblebee XB3's 1280x960) and scaled so
// that depths span a vehicle's range (the farthest point at `max_depth_m`),
// reprojected through StereoCameraModel into an organised cloud (unknown
// disparities give NaN points, as a stereo node's points2 does).

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "grey_image.h"
#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/mapping/point_cloud.h"

namespace hdr_stereo::test {

inline const std::vector<std::string>& middleburyScenes() {
  static const std::vector<std::string> scenes = {"Aloe",   "Art",   "Books",
                                                  "Cloth1", "Dolls", "Moebius"};
  return scenes;
}

// The cloud of `scene`'s view `view` (1 or 5) in the left optical frame, at
// width x height pixels.
inline mapping::PointCloud middleburyCloud(const std::string& data_dir, const std::string& scene,
                                           int view = 1,
                                           double max_depth_m = mapping::kConstantModelMaxRange,
                                           int width = 640, int height = 480) {
  const std::string path =
      data_dir + "/middlebury/" + scene + "/disp" + std::to_string(view) + ".png";
  const cv::Mat raw = readGreyImage(path);
  if (raw.empty()) throw std::runtime_error("cannot read " + path);
  const StereoCameraModel model = StereoCameraModel::reference(width, height);
  cv::Mat disparity;
  // Nearest neighbour keeps unknown (0) pixels unknown.
  cv::resize(raw, disparity, cv::Size(model.width, model.height), 0, 0, cv::INTER_NEAREST);
  double min_value = 255;
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      const int d = disparity.at<unsigned char>(v, u);
      if (d > 0 && d < min_value) min_value = d;
    }
  }
  // The smallest disparity becomes the one of max_depth_m.
  const double scale = model.disparityFromDepth(max_depth_m) / min_value;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  mapping::PointCloud cloud;
  cloud.reserve(static_cast<std::size_t>(model.width) * model.height);
  for (int v = 0; v < disparity.rows; ++v) {
    for (int u = 0; u < disparity.cols; ++u) {
      const int d = disparity.at<unsigned char>(v, u);
      if (d == 0) {
        cloud.emplace_back(nan, nan, nan);
      } else {
        cloud.push_back(model.reproject(u, v, d * scale).cast<float>());
      }
    }
  }
  return cloud;
}

// A camera pose in a world frame (x forward, z up) 1.5 m above the ground,
// looking along +x, slightly yawed so that rays are not axis-aligned.
inline Eigen::Isometry3d worldFromCamera(double yaw_rad = 0.3) {
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // z forward -> x, x right -> -y, y down -> -z
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() * optical_to_body;
  pose.translation() = Eigen::Vector3d(0.37, -0.21, 1.5);
  return pose;
}

}  // namespace hdr_stereo::test
