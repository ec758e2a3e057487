#include "hdr_stereo/sim/rasterizer.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hdr_stereo {
namespace sim {

namespace {

constexpr float kEmpty = -std::numeric_limits<float>::max();
constexpr double kEdgeSlack = 1e-6;  // closes hairline gaps between adjacent faces

struct Bounds {
  int u0, u1, v0, v1;  // inclusive; empty when u0 > u1
};

// Pixel bounding box of the quad's part in front of the near plane.
Bounds pixelBounds(const Eigen::Vector3d corners[4], const View& view) {
  std::vector<Eigen::Vector3d> polygon;
  if (view.orthographic) {
    polygon.assign(corners, corners + 4);
  } else {
    for (int i = 0; i < 4; ++i) {  // Sutherland-Hodgman against z = near
      const Eigen::Vector3d& a = corners[i];
      const Eigen::Vector3d& b = corners[(i + 1) % 4];
      const bool a_in = a.z() >= view.near_m, b_in = b.z() >= view.near_m;
      if (a_in) polygon.push_back(a);
      if (a_in != b_in) {
        const double f = (view.near_m - a.z()) / (b.z() - a.z());
        polygon.push_back(a + f * (b - a));
      }
    }
  }
  Bounds bounds{view.width, -1, view.height, -1};
  if (polygon.empty()) return bounds;
  double u_min = 1e30, u_max = -1e30, v_min = 1e30, v_max = -1e30;
  for (const auto& p : polygon) {
    const double u =
        view.orthographic ? view.fx * p.x() + view.cx : view.fx * p.x() / p.z() + view.cx;
    const double v =
        view.orthographic ? view.fy * p.y() + view.cy : view.fy * p.y() / p.z() + view.cy;
    u_min = std::min(u_min, u);
    u_max = std::max(u_max, u);
    v_min = std::min(v_min, v);
    v_max = std::max(v_max, v);
  }
  bounds.u0 = std::max(0, static_cast<int>(std::floor(u_min)));
  bounds.u1 = std::min(view.width - 1, static_cast<int>(std::ceil(u_max)));
  bounds.v0 = std::max(0, static_cast<int>(std::floor(v_min)));
  bounds.v1 = std::min(view.height - 1, static_cast<int>(std::ceil(v_max)));
  return bounds;
}

}  // namespace

void rasterize(const std::vector<Quad>& quads, const View& view, Raster* raster) {
  raster->key.create(view.height, view.width);
  raster->key.setTo(kEmpty);
  raster->quad.create(view.height, view.width);
  raster->quad.setTo(-1);
  raster->pixel_to_plane.assign(quads.size(), Eigen::Matrix3d::Zero());
  raster->depth_row.assign(quads.size(), Eigen::RowVector3d::Zero());

  const Eigen::Isometry3d view_from_world = view.world_from_view.inverse();
  const Eigen::Vector3d view_axis = view.world_from_view.linear().col(2);
  const Eigen::Vector3d eye = view.world_from_view.translation();
  Eigen::Matrix3d k;
  k << view.fx, 0.0, view.cx, 0.0, view.fy, view.cy, 0.0, 0.0, 1.0;
  const double max_key = view.orthographic ? std::numeric_limits<double>::max() : 1.0 / view.near_m;
  const double min_key = (!view.orthographic && view.far_m > 0.0) ? 1.0 / view.far_m : kEmpty;

  for (size_t index = 0; index < quads.size(); ++index) {
    const Quad& quad = quads[index];
    const Eigen::Vector3d normal = quad.edge_u.cross(quad.edge_v);
    // One-sided faces: skip those seen from behind.
    if (!view.two_sided &&
        (view.orthographic ? normal.dot(view_axis) >= 0.0 : normal.dot(eye - quad.origin) <= 0.0)) {
      continue;
    }
    // Plane coordinates (s, t, 1) -> view frame point.
    Eigen::Matrix3d plane_to_view;
    plane_to_view.col(0) = view_from_world.linear() * quad.edge_u;
    plane_to_view.col(1) = view_from_world.linear() * quad.edge_v;
    plane_to_view.col(2) = view_from_world * quad.origin;
    Eigen::Matrix3d plane_to_pixel;
    if (view.orthographic) {
      Eigen::Matrix3d xy1 = plane_to_view;
      xy1.row(2) << 0.0, 0.0, 1.0;
      plane_to_pixel = k * xy1;
      raster->depth_row[index] = plane_to_view.row(2);
    } else {
      plane_to_pixel = k * plane_to_view;
    }
    if (std::abs(plane_to_pixel.determinant()) < 1e-12) continue;  // seen edge-on
    const Eigen::Matrix3d h = plane_to_pixel.inverse();
    raster->pixel_to_plane[index] = h;

    Eigen::Vector3d corners[4] = {
        plane_to_view.col(2), plane_to_view.col(2) + plane_to_view.col(0),
        plane_to_view.col(2) + plane_to_view.col(0) + plane_to_view.col(1),
        plane_to_view.col(2) + plane_to_view.col(1)};
    const Bounds bounds = pixelBounds(corners, view);
    // Orthographic key: -z = -(depth_row . H p), affine in the pixel.
    const Eigen::RowVector3d key_row = -raster->depth_row[index] * h;
    const short id = static_cast<short>(index);
    for (int v = bounds.v0; v <= bounds.v1; ++v) {
      float* key = raster->key.ptr<float>(v);
      short* ids = raster->quad.ptr<short>(v);
      Eigen::Vector3d p = h * Eigen::Vector3d(bounds.u0, v, 1.0);
      double ortho_key = key_row.dot(Eigen::Vector3d(bounds.u0, v, 1.0));
      const Eigen::Vector3d step = h.col(0);
      const double key_step = key_row(0);
      for (int u = bounds.u0; u <= bounds.u1; ++u, p += step, ortho_key += key_step) {
        const double w = p.z();
        if (!view.orthographic && w <= 0.0) continue;
        const double slack = kEdgeSlack * std::abs(w);
        if (p.x() < -slack || p.x() > w + slack || p.y() < -slack || p.y() > w + slack) continue;
        const double depth_key = view.orthographic ? ortho_key : w;
        if (depth_key <= key[u] || depth_key > max_key || depth_key < min_key) continue;
        key[u] = static_cast<float>(depth_key);
        ids[u] = id;
      }
    }
  }
}

}  // namespace sim
}  // namespace hdr_stereo
