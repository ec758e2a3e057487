#pragma once

// Visibility of quads from a view by z-buffering: the camera's eyes (pinhole)
// and the sun's and sky's shadow maps (orthographic) use the same code. For a
// plane, pixel -> plane coordinates is a homography whose third output is
// 1/depth (pinhole), so the inside and depth tests need no division.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <vector>

#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

struct View {
  bool orthographic = false;
  int width = 0;
  int height = 0;
  // Pinhole: intrinsics [px]. Orthographic: fx, fy in pixels per metre.
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  // View frame: x right, y down, z along the view (optical convention).
  Eigen::Isometry3d world_from_view = Eigen::Isometry3d::Identity();
  double near_m = 0.02;    // pinhole: nearer surfaces are not drawn
  double far_m = 0.0;      // pinhole: farther surfaces are not drawn (0: no limit)
  bool two_sided = false;  // draw faces seen from behind too (shadow casters)
};

struct Raster {
  // Pinhole: 1/z [1/m], orthographic: -z [m]; larger is nearer. Lowest float where empty.
  cv::Mat1f key;
  cv::Mat1s quad;  // index of the visible quad, -1 where empty
  // Per quad: maps (u, v, 1) to (s*w, t*w, w); w = 1/z (pinhole) or 1 (orthographic).
  std::vector<Eigen::Matrix3d> pixel_to_plane;
  // Orthographic only, per quad: z = depth_row . (s, t, 1).
  std::vector<Eigen::RowVector3d> depth_row;
};

void rasterize(const std::vector<Quad>& quads, const View& view, Raster* raster);

}  // namespace hdr_stereo::sim
