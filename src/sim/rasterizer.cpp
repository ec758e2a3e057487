#include "hdr_stereo/sim/rasterizer.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hdr_stereo::sim {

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

// A face's span of one row: pixels u_begin..u_end, key k at u_begin, k_step per pixel.
struct Span {
  int v, u_begin, u_end;
  float k, k_step;
};

// Without a branch: the depth order flips along a row where faces cross,
// and a mispredicted branch there costs more than the stores.
inline void depthTest(float k, short id, float* key, short* ids) {
  const bool nearer = k > *key;
  *key = nearer ? k : *key;
  *ids = nearer ? id : *ids;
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

  std::vector<Span> spans;  // of the face's rows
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
    spans.clear();
    for (int v = bounds.v0; v <= bounds.v1; ++v) {
      // Along a row, s*w, t*w, w and the key are affine in u: each inside
      // condition is a half-line, so the face covers one span of the row.
      const Eigen::Vector3d at0 = h * Eigen::Vector3d(0.0, v, 1.0);
      const Eigen::Vector3d du = h.col(0);
      double lo = bounds.u0, hi = bounds.u1;
      auto keep = [&lo, &hi](double a, double b) {  // a * u + b >= 0
        if (a > 0.0) {
          lo = std::max(lo, -b / a);
        } else if (a < 0.0) {
          hi = std::min(hi, -b / a);
        } else if (b < 0.0) {
          hi = -1.0;
          lo = 1.0;
        }
      };
      const double slack_w = kEdgeSlack;
      keep(du.x() + slack_w * du.z(), at0.x() + slack_w * at0.z());                     // s >= 0
      keep(du.z() - du.x() + slack_w * du.z(), at0.z() - at0.x() + slack_w * at0.z());  // s <= 1
      keep(du.y() + slack_w * du.z(), at0.y() + slack_w * at0.z());                     // t >= 0
      keep(du.z() - du.y() + slack_w * du.z(), at0.z() - at0.y() + slack_w * at0.z());  // t <= 1
      double key_a = key_row(0), key_b = key_row(1) * v + key_row(2);
      if (!view.orthographic) {
        key_a = du.z();
        key_b = at0.z();
        keep(key_a, key_b - 1e-12);                       // in front of the eye
        keep(-key_a, max_key - key_b);                    // beyond the near plane
        if (min_key > 0.0) keep(key_a, key_b - min_key);  // within the far limit
      }
      if (!(lo <= hi)) continue;  // also before the casts: lo may be huge
      const int u_begin = static_cast<int>(std::ceil(lo - 1e-9));
      const int u_end = static_cast<int>(std::floor(hi + 1e-9));
      if (u_begin > u_end) continue;
      spans.push_back({v, u_begin, u_end, static_cast<float>(key_a * u_begin + key_b),
                       static_cast<float>(key_a)});
    }
    // The depth test, two rows at a time: the key steps along a row by
    // adding, a chain of dependent additions that one row alone waits on.
    size_t i = 0;
    for (; i + 1 < spans.size(); i += 2) {
      const Span& a = spans[i];
      const Span& b = spans[i + 1];
      float* key_a_row = raster->key.ptr<float>(a.v) + a.u_begin;
      short* ids_a = raster->quad.ptr<short>(a.v) + a.u_begin;
      float* key_b_row = raster->key.ptr<float>(b.v) + b.u_begin;
      short* ids_b = raster->quad.ptr<short>(b.v) + b.u_begin;
      const int n_a = a.u_end - a.u_begin + 1, n_b = b.u_end - b.u_begin + 1;
      const int both = std::min(n_a, n_b);
      float k_a = a.k, k_b = b.k;
      int u = 0;
      for (; u < both; ++u, k_a += a.k_step, k_b += b.k_step) {
        depthTest(k_a, id, key_a_row + u, ids_a + u);
        depthTest(k_b, id, key_b_row + u, ids_b + u);
      }
      for (int w = u; w < n_a; ++w, k_a += a.k_step) depthTest(k_a, id, key_a_row + w, ids_a + w);
      for (int w = u; w < n_b; ++w, k_b += b.k_step) depthTest(k_b, id, key_b_row + w, ids_b + w);
    }
    if (i < spans.size()) {
      const Span& a = spans[i];
      float* key_row = raster->key.ptr<float>(a.v) + a.u_begin;
      short* ids = raster->quad.ptr<short>(a.v) + a.u_begin;
      float k = a.k;
      for (int u = 0; u <= a.u_end - a.u_begin; ++u, k += a.k_step) {
        depthTest(k, id, key_row + u, ids + u);
      }
    }
  }
}

}  // namespace hdr_stereo::sim
