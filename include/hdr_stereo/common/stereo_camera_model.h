#pragma once

#include <Eigen/Core>
#include <string>

namespace hdr_stereo {

// A rectified pinhole stereo pair: both eyes share the intrinsics, the right eye
// sits baseline_m along the left eye's +x axis. Disparity d = u_left - u_right.
struct StereoCameraModel {
  int width = 640;          // [pixels]
  int height = 480;         // [pixels]
  double fx = 0.0;          // focal length [pixels]
  double fy = 0.0;          // [pixels]
  double cx = 0.0;          // principal point [pixels]
  double cy = 0.0;          // [pixels]
  double baseline_m = 0.0;  // [m]

  // The paper's rig: 8 mm lenses on 6 um pixels of a 1/3" sensor, 90 mm baseline.
  // Other resolutions keep the sensor and field of view (the pixels scale).
  static StereoCameraModel reference(int width = 640, int height = 480);

  double depthFromDisparity(double disparity) const { return fx * baseline_m / disparity; }
  double disparityFromDepth(double depth) const { return fx * baseline_m / depth; }

  // 3-D point in the left optical frame (x right, y down, z forward) [m].
  Eigen::Vector3d reproject(double u, double v, double disparity) const;
  // Pixel of a left-optical-frame point; z must be positive.
  Eigen::Vector2d project(const Eigen::Vector3d& point) const;

  // Empty when the model is usable, else what is wrong, naming the field.
  std::string validate() const;
};

}  // namespace hdr_stereo
