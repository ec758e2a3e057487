#include "hdr_stereo/sim/light_maps.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hdr_stereo/sim/rasterizer.h"

namespace hdr_stereo::sim {

namespace {

constexpr int kMaxLightMapSide = 256;
constexpr int kSunShadowMapSide = 2048;
constexpr int kSkyShadowMapSide = 256;
constexpr double kLampCutoffLux = 0.01;  // lamp light below this is not traced

// Shadows of a directional light (sun, one sky direction): an orthographic
// depth map of all faces seen from the light, compared with 2x2 filtering.
class DirectionalShadow {
 public:
  DirectionalShadow(const std::vector<Quad>& quads, const Eigen::Vector3d& toward_light, int side) {
    const Eigen::Vector3d axis = -toward_light.normalized();  // light travel
    Eigen::Vector3d x = axis.unitOrthogonal();
    Eigen::Matrix3d rotation;
    rotation.col(0) = x;
    rotation.col(1) = axis.cross(x);
    rotation.col(2) = axis;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e30), hi = Eigen::Vector3d::Constant(-1e30);
    for (const auto& q : quads) {
      const Eigen::Vector3d corners[4] = {q.origin, q.origin + q.edge_u, q.origin + q.edge_v,
                                          q.origin + q.edge_u + q.edge_v};
      for (const auto& corner : corners) {
        const Eigen::Vector3d p = rotation.transpose() * corner;
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    const double extent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-3});
    view_.orthographic = true;
    view_.two_sided = true;
    view_.fx = view_.fy = (side - 2) / extent;
    view_.width = static_cast<int>(std::ceil((hi.x() - lo.x()) * view_.fx)) + 2;
    view_.height = static_cast<int>(std::ceil((hi.y() - lo.y()) * view_.fy)) + 2;
    view_.cx = -lo.x() * view_.fx + 0.5;
    view_.cy = -lo.y() * view_.fy + 0.5;
    view_.world_from_view.linear() = rotation;
    view_.world_from_view.translation() = rotation * Eigen::Vector3d(0, 0, lo.z() - 1.0);
    pixel_m_ = 1.0 / view_.fx;
    rasterize(quads, view_, &raster_);
    view_from_world_ = view_.world_from_view.inverse();
  }

  // Fraction of the light reaching `point` on a face with `normal`.
  double visibility(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
    // Normal offset against self-shadowing of the receiving face.
    const Eigen::Vector3d p = view_from_world_ * (point + normal * (2.0 * pixel_m_));
    const double u = view_.fx * p.x() + view_.cx, v = view_.fy * p.y() + view_.cy;
    const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
    const double fu = u - u0, fv = v - v0;
    const double bias = 1.5 * pixel_m_ + 0.005;
    double lit = 0.0;
    for (int dv = 0; dv <= 1; ++dv) {
      for (int du = 0; du <= 1; ++du) {
        const int uu = std::clamp(u0 + du, 0, view_.width - 1);
        const int vv = std::clamp(v0 + dv, 0, view_.height - 1);
        const float key = raster_.key(vv, uu);
        const bool visible = raster_.quad(vv, uu) < 0 || p.z() <= -key + bias;
        if (visible) lit += (du ? fu : 1.0 - fu) * (dv ? fv : 1.0 - fv);
      }
    }
    return lit;
  }

 private:
  View view_;
  Raster raster_;
  Eigen::Isometry3d view_from_world_;
  double pixel_m_ = 0.0;
};

// Ray-face tests for lamp shadows.
struct Occluder {
  Eigen::Vector3d origin, normal, dual_u, dual_v;
};

std::vector<Occluder> occluders(const std::vector<Quad>& quads) {
  std::vector<Occluder> list;
  for (const auto& q : quads) {
    Occluder o;
    o.origin = q.origin;
    o.normal = q.normal();
    // Dual basis: s = dual_u . (p - origin), t = dual_v . (p - origin).
    Eigen::Matrix<double, 3, 2> edges;
    edges << q.edge_u, q.edge_v;
    const Eigen::Matrix<double, 2, 3> dual =
        (edges.transpose() * edges).inverse() * edges.transpose();
    o.dual_u = dual.row(0).transpose();
    o.dual_v = dual.row(1).transpose();
    list.push_back(o);
  }
  return list;
}

bool segmentBlocked(const std::vector<Occluder>& list, size_t self, const Eigen::Vector3d& from,
                    const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = to - from;
  for (size_t i = 0; i < list.size(); ++i) {
    if (i == self) continue;
    const Occluder& o = list[i];
    const double denom = o.normal.dot(d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = o.normal.dot(o.origin - from) / denom;
    if (t <= 1e-6 || t >= 1.0 - 1e-6) continue;
    const Eigen::Vector3d hit = from + t * d - o.origin;
    const double s = o.dual_u.dot(hit), r = o.dual_v.dot(hit);
    if (s >= 0.0 && s <= 1.0 && r >= 0.0 && r <= 1.0) return true;
  }
  return false;
}

double spotFactor(const Light& lamp, const Eigen::Vector3d& from_lamp) {
  if (lamp.cone_deg >= 180.0) return 1.0;
  const double angle =
      std::acos(std::clamp(lamp.direction.dot(from_lamp.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
  if (angle <= lamp.cone_deg) return 1.0;
  if (lamp.falloff_deg <= 0.0 || angle >= lamp.cone_deg + lamp.falloff_deg) return 0.0;
  const double f = 1.0 - (angle - lamp.cone_deg) / lamp.falloff_deg;
  return f * f * (3.0 - 2.0 * f);  // smooth edge of the beam
}

// Directions over the upper hemisphere, uniform in solid angle (a spiral).
std::vector<Eigen::Vector3d> skyDirections(int count) {
  std::vector<Eigen::Vector3d> directions;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (i + 0.5) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return directions;
}

}  // namespace

cv::Size lightMapSize(const Quad& quad, double lightmap_texel_m) {
  return {std::clamp(static_cast<int>(std::ceil(quad.edge_u.norm() / lightmap_texel_m)), 2,
                     kMaxLightMapSide),
          std::clamp(static_cast<int>(std::ceil(quad.edge_v.norm() / lightmap_texel_m)), 2,
                     kMaxLightMapSide)};
}

std::vector<FaceLightMap> computeLightMaps(const Scene& scene) {
  const auto& quads = scene.quads;
  std::vector<FaceLightMap> maps(quads.size());

  struct Directional {
    DirectionalShadow shadow;
    Eigen::Vector3d toward;
    double lux_per_cos;  // illuminance on a face with n.l = 1
    bool sun;
  };
  std::vector<Directional> directionals;
  for (const auto& light : scene.lights) {
    if (light.kind == Light::Kind::kSun && light.illuminance_lux > 0.0) {
      directionals.push_back({DirectionalShadow(quads, light.direction, kSunShadowMapSide),
                              light.direction, light.illuminance_lux, true});
    } else if (light.kind == Light::Kind::kSky && light.illuminance_lux > 0.0) {
      const auto directions = skyDirections(light.sky_directions);
      double cos_sum = 0.0;
      for (const auto& d : directions) cos_sum += d.z();
      // Scaled so that an open horizontal face receives illuminance_lux.
      for (const auto& d : directions) {
        directionals.push_back({DirectionalShadow(quads, d, kSkyShadowMapSide), d,
                                light.illuminance_lux / cos_sum, false});
      }
    }
  }
  const auto blockers = occluders(quads);

  for (size_t index = 0; index < quads.size(); ++index) {
    const Quad& quad = quads[index];
    FaceLightMap& map = maps[index];
    map.lamps.resize(scene.lights.size());
    if (quad.emission_cd_m2 > 0.0) continue;
    const cv::Size size = lightMapSize(quad, scene.lightmap_texel_m);
    const int nu = size.width;
    const int nv = size.height;
    const Eigen::Vector3d normal = quad.normal();
    map.fixed = cv::Mat1f(nv, nu, 0.0f);
    const bool glossy = quad.texture.specular > 0.0;
    if (glossy) map.sun = cv::Mat1f(nv, nu, 0.0f);
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      const Light& light = scene.lights[l];
      if (light.kind == Light::Kind::kLamp) map.lamps[l] = cv::Mat1f(nv, nu, 0.0f);
    }
    std::vector<bool> lamp_used(scene.lights.size(), false);
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const Eigen::Vector3d point =
            quad.origin + (i + 0.5) / nu * quad.edge_u + (j + 0.5) / nv * quad.edge_v;
        double fixed = 0.0;
        for (const auto& d : directionals) {
          const double cosine = normal.dot(d.toward);
          if (cosine <= 0.0) continue;
          const double lux = d.lux_per_cos * cosine * d.shadow.visibility(point, normal);
          fixed += lux;
          if (glossy && d.sun) map.sun(j, i) += static_cast<float>(lux);
        }
        for (size_t l = 0; l < scene.lights.size(); ++l) {
          const Light& light = scene.lights[l];
          if (light.kind == Light::Kind::kAmbient) {
            const bool inside =
                !light.has_region || ((point.array() >= light.region_min.array()).all() &&
                                      (point.array() <= light.region_max.array()).all());
            if (inside) fixed += light.illuminance_lux;
          } else if (light.kind == Light::Kind::kLamp) {
            const Eigen::Vector3d to_lamp = light.position - point;
            const double distance = to_lamp.norm();
            if (distance < 1e-6 || (light.range_m > 0.0 && distance > light.range_m)) continue;
            const double cosine = normal.dot(to_lamp) / distance;
            if (cosine <= 0.0) continue;
            const double lux =
                light.intensity_cd * spotFactor(light, -to_lamp) * cosine / (distance * distance);
            if (lux < kLampCutoffLux) continue;
            if (segmentBlocked(blockers, index, point + normal * 1e-3, light.position)) continue;
            map.lamps[l](j, i) = static_cast<float>(lux);
            lamp_used[l] = true;
          }
        }
        map.fixed(j, i) = static_cast<float>(fixed);
      }
    }
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      if (!lamp_used[l]) map.lamps[l].release();
    }
  }
  return maps;
}

}  // namespace hdr_stereo::sim
