#include "hdr_stereo/sim/scene_renderer.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "hdr_stereo/sim/surface_texture.h"

namespace hdr_stereo::sim {

namespace {
constexpr int kMaxMipLevels = 12;

// std::ilogb of a positive float >= 2 (normal, or +inf: above every mip
// level), from its exponent bits: the library call costs the shading of far
// surfaces more than the lookup.
inline int floatExponent(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return static_cast<int>((bits >> 23) & 0xffu) - 127;
}

// Bilinear lookup at texture coordinates s, t in [0, 1] (clamped at the border).
inline float sampleBilinear(const SceneRenderer::MipView& texture, float s, float t) {
  const float x = std::clamp(s * texture.cols - 0.5f, 0.0f, texture.max_x);
  const float y = std::clamp(t * texture.rows - 0.5f, 0.0f, texture.max_y);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = x - x0, fy = y - y0;
  const float* row0 = texture.data + y0 * texture.stride + x0;
  const float* row1 = row0 + texture.stride;
  const float top = row0[0] + fx * (row0[1] - row0[0]);
  const float bottom = row1[0] + fx * (row1[1] - row1[0]);
  return top + fy * (bottom - top);
}

// Mip chain of a luminance texture, level 0 the texture itself.
std::vector<cv::Mat1f> mipChain(const cv::Mat1f& luminance) {
  std::vector<cv::Mat1f> mips(1, luminance);
  while (static_cast<int>(mips.size()) < kMaxMipLevels &&
         std::min(mips.back().cols, mips.back().rows) > 2) {
    cv::Mat1f half;
    const cv::Mat1f& last = mips.back();
    cv::resize(last, half, cv::Size((last.cols + 1) / 2, (last.rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    mips.push_back(half);
  }
  return mips;
}

// Lambertian: L = albedo * E / pi, E upsampled to the albedo's texels.
cv::Mat1f lambertian(const cv::Mat1f& albedo, const cv::Mat1f& irradiance) {
  cv::Mat1f upsampled;
  cv::resize(irradiance, upsampled, albedo.size(), 0, 0, cv::INTER_LINEAR);
  return albedo.mul(upsampled) * (1.0 / M_PI);
}
}  // namespace

double flickerFactor(double hz, double depth, double start_s, double shutter_s) {
  if (hz <= 0.0 || depth <= 0.0) return 1.0;
  const double w = 2.0 * M_PI * hz;
  // Mean of cos(w t) over the shutter, its limit cos(w t0) for a short one.
  const double mean_cos =
      w * shutter_s < 1e-6
          ? std::cos(w * start_s)
          : (std::sin(w * (start_s + shutter_s)) - std::sin(w * start_s)) / (w * shutter_s);
  return 1.0 + depth * mean_cos;
}

SceneRenderer::SceneRenderer(Scene scene, const RendererOptions& options)
    : scene_(std::move(scene)), options_(options) {
  if (options_.weak_textures) {
    for (auto& quad : scene_.quads) {
      if (quad.texture.realistic_contrast >= 0.0) {
        quad.texture.contrast = quad.texture.realistic_contrast;
      }
    }
  }
  if (options_.indirect_light) {
    for (auto& light : scene_.lights) {
      if (light.kind == Light::Kind::kAmbient && light.stands_in_for_bounce) {
        light.illuminance_lux = 0.0;
      }
    }
  }
  light_maps_ = computeLightMaps(scene_);
  flicker_group_.assign(scene_.lights.size(), -1);
  if (options_.flicker) {
    for (size_t l = 0; l < scene_.lights.size(); ++l) {
      const Light& light = scene_.lights[l];
      if (light.kind != Light::Kind::kLamp || light.flicker_hz <= 0.0 ||
          light.flicker_depth <= 0.0) {
        continue;
      }
      const auto it = std::find(flicker_hz_.begin(), flicker_hz_.end(), light.flicker_hz);
      flicker_group_[l] = static_cast<int>(it - flicker_hz_.begin());
      if (it == flicker_hz_.end()) flicker_hz_.push_back(light.flicker_hz);
    }
    flicker_factor_.assign(flicker_hz_.size(), 0.0);  // every lamp at its mean
  }
  gloss_index_.assign(scene_.quads.size(), -1);
  if (options_.gloss) {
    for (size_t i = 0; i < scene_.quads.size(); ++i) {
      const Quad& quad = scene_.quads[i];
      if (quad.texture.specular <= 0.0 || quad.emission_cd_m2 > 0.0) continue;
      const FaceLightMap& map = light_maps_[i];
      Gloss gloss;
      gloss.origin = quad.origin.cast<float>();
      gloss.edge_u = quad.edge_u.cast<float>();
      gloss.edge_v = quad.edge_v.cast<float>();
      gloss.normal = quad.normal().cast<float>();
      const double m = quad.texture.shininess;
      gloss.lobe_scale = static_cast<float>(quad.texture.specular * (m + 8.0) / (8.0 * M_PI));
      gloss.shininess = static_cast<float>(m);
      gloss.min_cos = static_cast<float>(std::pow(1e-3, 1.0 / m));
      for (size_t l = 0; l < scene_.lights.size(); ++l) {
        const Light& light = scene_.lights[l];
        GlossLight lit;
        lit.light = l;
        lit.flicker_group = flicker_group_[l];
        lit.flicker_depth = static_cast<float>(light.flicker_depth);
        // Only lights that reach the face: each costs every pixel of it.
        if (light.kind == Light::Kind::kSun && !map.sun.empty() && cv::countNonZero(map.sun) > 0) {
          lit.directional = true;
          lit.direction = light.direction.normalized().cast<float>();
          lit.irradiance = map.sun;  // one sun layer: scenes have one sun
        } else if (light.kind == Light::Kind::kLamp && !map.lamps[l].empty() &&
                   cv::countNonZero(map.lamps[l]) > 0) {
          lit.directional = false;
          lit.position = light.position.cast<float>();
          lit.irradiance = map.lamps[l].clone();  // direct only: before the bounce is added
        } else {
          continue;
        }
        gloss.lights.push_back(std::move(lit));
      }
      if (gloss.lights.empty()) continue;
      gloss_index_[i] = static_cast<int>(gloss_.size());
      gloss_.push_back(std::move(gloss));
    }
  }
  surfaces_.resize(scene_.quads.size());
  std::vector<double> mean_albedo(scene_.quads.size());
  for (size_t i = 0; i < scene_.quads.size(); ++i) {
    Surface& surface = surfaces_[i];
    surface.albedo = makeAlbedoTexture(scene_.quads[i]);
    surface.texel_m = std::max(scene_.quads[i].edge_u.norm() / surface.albedo.cols,
                               scene_.quads[i].edge_v.norm() / surface.albedo.rows);
    mean_albedo[i] = cv::mean(surface.albedo)[0];
  }
  if (options_.indirect_light) {
    addIndirectLight(scene_, mean_albedo, options_.indirect, &light_maps_);
  }
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    if (scene_.lights[l].kind == Light::Kind::kSky) sky_ = static_cast<int>(l);
  }
  lamp_on_.resize(scene_.lights.size());
  for (size_t l = 0; l < scene_.lights.size(); ++l) lamp_on_[l] = scene_.lights[l].isOnAt(0.0);
  for (size_t i = 0; i < surfaces_.size(); ++i) combine(i);
}

bool SceneRenderer::setLampSchedule(const std::string& lamp,
                                    const std::vector<LampInterval>& schedule) {
  const int index = scene_.findLamp(lamp);
  if (index < 0) return false;
  scene_.lights[index].schedule = schedule;
  setTime(time_s_);  // switches the lamp now if the new schedule says so
  return true;
}

void SceneRenderer::setTime(double time_s) {
  std::vector<bool> changed(scene_.lights.size(), false);
  bool any = false;
  for (size_t l = 0; l < scene_.lights.size(); ++l) {
    const bool on = scene_.lights[l].isOnAt(time_s);
    if (on != lamp_on_[l]) {
      lamp_on_[l] = on;
      changed[l] = any = true;
    }
  }
  time_s_ = time_s;
  if (!any) return;
  for (size_t i = 0; i < surfaces_.size(); ++i) {
    for (size_t l = 0; l < changed.size(); ++l) {
      if (changed[l] && !light_maps_[i].lamps[l].empty()) {
        combine(i);
        break;
      }
    }
  }
}

void SceneRenderer::combine(size_t index) {
  const Quad& quad = scene_.quads[index];
  Surface& surface = surfaces_[index];
  cv::Mat1f luminance;
  surface.steady.clear();
  surface.modulated.clear();
  if (quad.emission_cd_m2 > 0.0) {
    const double mean = std::max(cv::mean(surface.albedo)[0], 1e-6);
    luminance = surface.albedo * (quad.emission_cd_m2 / mean);
  } else {
    const FaceLightMap& map = light_maps_[index];
    cv::Mat1f irradiance = map.fixed.clone();
    std::vector<cv::Mat1f> modulated(flicker_hz_.size());
    for (size_t l = 0; l < map.lamps.size(); ++l) {
      if (!lamp_on_[l] || map.lamps[l].empty()) continue;
      irradiance += map.lamps[l];
      const int group = flicker_group_[l];
      if (group < 0) continue;
      // The lamp's swing about its mean: depth x its irradiance.
      const cv::Mat1f swing = map.lamps[l] * scene_.lights[l].flicker_depth;
      if (modulated[group].empty()) {
        modulated[group] = swing;
      } else {
        modulated[group] += swing;
      }
    }
    luminance = lambertian(surface.albedo, irradiance);
    if (std::any_of(modulated.begin(), modulated.end(),
                    [](const cv::Mat1f& swing) { return !swing.empty(); })) {
      surface.modulated.resize(modulated.size());
    }
    for (size_t g = 0; g < surface.modulated.size(); ++g) {
      if (!modulated[g].empty()) {
        surface.modulated[g] = mipChain(lambertian(surface.albedo, modulated[g]));
      }
    }
  }
  surface.mips = mipChain(luminance);
  if (!surface.modulated.empty()) {
    for (const cv::Mat1f& mip : surface.mips) surface.steady.push_back(mip.clone());
    applyFlicker(index);
  }
  surface.views.clear();
  for (const cv::Mat1f& mip : surface.mips) {
    MipView view;
    view.data = mip.ptr<float>();
    view.stride = mip.step1();
    view.cols = static_cast<float>(mip.cols);
    view.rows = static_cast<float>(mip.rows);
    view.max_x = mip.cols - 1.001f;
    view.max_y = mip.rows - 1.001f;
    surface.views.push_back(view);
  }
}

void SceneRenderer::applyFlicker(size_t index) {
  Surface& surface = surfaces_[index];
  for (size_t k = 0; k < surface.mips.size(); ++k) {
    // In place: the mips' views keep pointing at their data.
    surface.steady[k].copyTo(surface.mips[k]);
    for (size_t g = 0; g < surface.modulated.size(); ++g) {
      if (surface.modulated[g].empty()) continue;
      cv::scaleAdd(surface.modulated[g][k], flicker_factor_[g], surface.mips[k], surface.mips[k]);
    }
  }
}

void SceneRenderer::setExposureInterval(double start_s, double shutter_s) {
  if (flicker_hz_.empty()) return;
  bool changed = false;
  for (size_t g = 0; g < flicker_hz_.size(); ++g) {
    const double factor = flickerFactor(flicker_hz_[g], 1.0, start_s, shutter_s) - 1.0;
    if (factor != flicker_factor_[g]) changed = true;
    flicker_factor_[g] = factor;
  }
  if (!changed) return;
  for (size_t i = 0; i < surfaces_.size(); ++i) {
    if (!surfaces_[i].modulated.empty()) applyFlicker(i);
  }
}

float SceneRenderer::specular(const Gloss& gloss, const Eigen::Vector3f& eye_centre, float s,
                              float t) const {
  const Eigen::Vector3f point = gloss.origin + s * gloss.edge_u + t * gloss.edge_v;
  const Eigen::Vector3f to_eye = (eye_centre - point).normalized();
  float sum = 0.0f;
  for (const GlossLight& lit : gloss.lights) {
    if (!lit.directional && !lamp_on_[lit.light]) continue;
    const Eigen::Vector3f to_light =
        lit.directional ? lit.direction : Eigen::Vector3f((lit.position - point).normalized());
    const Eigen::Vector3f half = to_eye + to_light;
    const float n_dot_h = gloss.normal.dot(half) / half.norm();
    if (!(n_dot_h > gloss.min_cos)) continue;
    const cv::Mat1f& map = lit.irradiance;
    const int i = std::clamp(static_cast<int>(s * map.cols), 0, map.cols - 1);
    const int j = std::clamp(static_cast<int>(t * map.rows), 0, map.rows - 1);
    float irradiance = map(j, i);
    if (lit.flicker_group >= 0) {
      irradiance *=
          1.0f + static_cast<float>(flicker_factor_[lit.flicker_group]) * lit.flicker_depth;
    }
    sum += gloss.lobe_scale * std::pow(n_dot_h, gloss.shininess) * irradiance;
  }
  return sum;
}

SceneRenderer::Eye SceneRenderer::prepareEye(const Eigen::Isometry3d& world_from_camera,
                                             const StereoCameraModel& model, Raster* raster) const {
  View view;
  view.width = model.width;
  view.height = model.height;
  view.fx = model.fx;
  view.fy = model.fy;
  view.cx = model.cx;
  view.cy = model.cy;
  view.world_from_view = world_from_camera;
  view.far_m = scene_.max_range_m;
  rasterize(scene_.quads, view, raster);

  Eye eye;
  eye.raster = raster;
  eye.faces.resize(scene_.quads.size());
  for (size_t i = 0; i < eye.faces.size(); ++i) {
    const Eigen::Matrix3d& h = raster->pixel_to_plane[i];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) eye.faces[i].h[3 * r + c] = static_cast<float>(h(r, c));
    }
    eye.faces[i].mip_per_z = static_cast<float>(1.0 / (model.fx * surfaces_[i].texel_m));
    eye.faces[i].max_level = static_cast<int>(surfaces_[i].mips.size()) - 1;
    eye.faces[i].levels = surfaces_[i].views.data();
    eye.faces[i].gloss = gloss_index_[i] >= 0 ? &gloss_[gloss_index_[i]] : nullptr;
  }
  eye.centre = world_from_camera.translation().cast<float>();
  // Sky luminance depends on the ray's elevation: world z of (x/z, y/z, 1).
  const Eigen::Matrix3d& rotation = world_from_camera.linear();
  eye.up = rotation.row(2);
  return eye;
}

void SceneRenderer::shadeRow(const Eye& eye, const StereoCameraModel& model, int v, float* out,
                             float* z_out) const {
  const Light* sky = sky_ >= 0 ? &scene_.lights[sky_] : nullptr;
  const float infinity = std::numeric_limits<float>::infinity();
  const float horizon = sky ? static_cast<float>(sky->horizon_cd_m2) : 0.0f;
  const float zenith_minus_horizon =
      sky ? static_cast<float>(sky->zenith_cd_m2 - sky->horizon_cd_m2) : 0.0f;
  const float background = static_cast<float>(scene_.background_cd_m2);
  const float inv_fx = static_cast<float>(1.0 / model.fx);
  const short* ids = eye.raster->quad.ptr<short>(v);
  const float* keys = eye.raster->key.ptr<float>(v);
  const float fv = static_cast<float>(v);
  // Ray (x, y, 1) of pixel u: x = (u - cx) / fx; its world z is affine in x.
  const float y = static_cast<float>((v - model.cy) / model.fy);
  const float up_x = static_cast<float>(eye.up(0));
  const float up_rest = static_cast<float>(eye.up(1) * y + eye.up(2));
  const float y2_plus_1 = y * y + 1.0f;
  for (int u = 0; u < model.width; ++u) {
    const int id = ids[u];
    if (id < 0 || !(keys[u] > 0.0f)) {
      float value = background;
      if (sky) {
        const float x = (u - static_cast<float>(model.cx)) * inv_fx;
        const float elevation = std::max(0.0f, (up_x * x + up_rest) / std::sqrt(x * x + y2_plus_1));
        value = horizon + zenith_minus_horizon * elevation;
      }
      out[u] = value;
      if (z_out) z_out[u] = infinity;
      continue;
    }
    const FaceView& face = eye.faces[id];
    const float fu = static_cast<float>(u);
    const float w = keys[u];
    const float inv_w = 1.0f / w;
    const float s = (face.h[0] * fu + face.h[1] * fv + face.h[2]) * inv_w;
    const float t = (face.h[3] * fu + face.h[4] * fv + face.h[5]) * inv_w;
    const float footprint = inv_w * face.mip_per_z;
    const int level = footprint < 2.0f ? 0 : std::min(floatExponent(footprint), face.max_level);
    out[u] = sampleBilinear(face.levels[level], s, t);
    if (face.gloss) out[u] += specular(*face.gloss, eye.centre, s, t);
    if (z_out) z_out[u] = inv_w;
  }
}

void SceneRenderer::render(const Eigen::Isometry3d& world_from_camera,
                           const StereoCameraModel& model, cv::Mat1f* luminance, cv::Mat1f* depth) {
  const Eye eye = prepareEye(world_from_camera, model, &raster_);
  luminance->create(model.height, model.width);
  if (depth) depth->create(model.height, model.width);
  for (int v = 0; v < model.height; ++v) {
    shadeRow(eye, model, v, luminance->ptr<float>(v), depth ? depth->ptr<float>(v) : nullptr);
  }
}

void SceneRenderer::renderSum(const std::vector<Eigen::Isometry3d>& world_from_cameras,
                              const std::vector<const cv::Mat1f*>& rendered,
                              const StereoCameraModel& model, cv::Mat1f* sum) {
  const size_t n = world_from_cameras.size();
  CV_Assert(rendered.empty() || rendered.size() == n);
  if (sub_pose_rasters_.size() < n) sub_pose_rasters_.resize(n);
  std::vector<Eye> eyes(n);
  for (size_t k = 0; k < n; ++k) {
    const cv::Mat1f* given = rendered.empty() ? nullptr : rendered[k];
    if (given) {
      CV_Assert(given->rows == model.height && given->cols == model.width);
    } else {
      eyes[k] = prepareEye(world_from_cameras[k], model, &sub_pose_rasters_[k]);
    }
  }
  sum->create(model.height, model.width);
  std::vector<float> row(model.width);
  // Row by row through all poses: a row of one pose reads nearly the texels
  // the same row of the pose before read, still in the cache.
  for (int v = 0; v < model.height; ++v) {
    float* out = sum->ptr<float>(v);
    std::fill(out, out + model.width, 0.0f);
    for (size_t k = 0; k < n; ++k) {
      const cv::Mat1f* given = rendered.empty() ? nullptr : rendered[k];
      const float* add = given ? given->ptr<float>(v) : row.data();
      if (!given) shadeRow(eyes[k], model, v, row.data(), nullptr);
      for (int u = 0; u < model.width; ++u) out[u] += add[u];
    }
  }
}

}  // namespace hdr_stereo::sim
