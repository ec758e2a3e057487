#include "hdr_stereo/sim/indirect_light.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "hdr_stereo/sim/rasterizer.h"

namespace hdr_stereo::sim {

namespace {

// Cosine-weighted solid angle of each hemicube pixel: top face at z = 1 over
// [-1, 1]^2, side faces at distance 1 over [-1, 1] x [0, 1] in height h along
// the normal. Top: dA / (x^2 + y^2 + 1)^2; side: h dA / (x^2 + h^2 + 1)^2.
struct HemicubeFace {
  View view;
  cv::Mat1f weight;
};

std::vector<HemicubeFace> hemicubeFaces(int side) {
  const int half = side / 2;
  const double pixel = 2.0 / side;
  std::vector<HemicubeFace> faces(5);
  for (int f = 0; f < 5; ++f) {
    HemicubeFace& face = faces[f];
    face.view.width = side;
    face.view.height = f == 0 ? side : half;
    face.view.fx = face.view.fy = side / 2.0;
    face.view.cx = face.view.cy = (side - 1) / 2.0;  // rows 0..half-1 span y in [-1, 0]
    face.view.near_m = 0.005;
    face.weight.create(face.view.height, face.view.width);
    for (int v = 0; v < face.view.height; ++v) {
      for (int u = 0; u < side; ++u) {
        const double x = (u - face.view.cx) / face.view.fx;
        const double y = (v - face.view.cy) / face.view.fy;
        const double r2 = x * x + y * y + 1.0;
        const double cosine_term = f == 0 ? 1.0 : -y;  // side faces: h = -y
        face.weight(v, u) = static_cast<float>(cosine_term * pixel * pixel / (r2 * r2));
      }
    }
  }
  return faces;
}

// Rotation of hemicube face f (view frame x right, y down, z forward) for a
// patch with normal n and tangents a, b: face 0 looks along n; faces 1..4
// look along +-a, +-b with image up (-y) towards n.
Eigen::Matrix3d faceRotation(int f, const Eigen::Vector3d& n, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b) {
  Eigen::Vector3d z, y;
  switch (f) {
    case 0:
      z = n;
      y = b;
      break;
    case 1:
      z = a;
      y = -n;
      break;
    case 2:
      z = -a;
      y = -n;
      break;
    case 3:
      z = b;
      y = -n;
      break;
    default:
      z = -b;
      y = -n;
      break;
  }
  Eigen::Matrix3d r;
  r.col(0) = y.cross(z);
  r.col(1) = y;
  r.col(2) = z;
  return r;
}

// Luminance layers of a source face at plane coordinates s, t: [0] fixed
// lights, [1 + k] lamp k (of `lamps`).
struct SourceLayers {
  std::vector<cv::Mat1f> layers;  // empty Mat: contributes nothing
};

float lookup(const cv::Mat1f& map, double s, double t) {
  const int i = std::clamp(static_cast<int>(s * map.cols), 0, map.cols - 1);
  const int j = std::clamp(static_cast<int>(t * map.rows), 0, map.rows - 1);
  return map(j, i);
}

}  // namespace

void addIndirectLight(const Scene& scene, const std::vector<double>& mean_albedo,
                      const IndirectLightOptions& options, std::vector<FaceLightMap>* maps) {
  const auto& quads = scene.quads;
  std::vector<int> lamps;
  for (size_t l = 0; l < scene.lights.size(); ++l) {
    if (scene.lights[l].kind == Light::Kind::kLamp) lamps.push_back(static_cast<int>(l));
  }
  const size_t layer_count = 1 + lamps.size();
  // Outgoing luminance of every face after direct light, per layer.
  std::vector<SourceLayers> sources(quads.size());
  for (size_t q = 0; q < quads.size(); ++q) {
    sources[q].layers.resize(layer_count);
    const FaceLightMap& map = (*maps)[q];
    if (quads[q].emission_cd_m2 > 0.0) {
      sources[q].layers[0] = cv::Mat1f(1, 1, static_cast<float>(quads[q].emission_cd_m2));
      continue;
    }
    const double reflect = mean_albedo[q] / M_PI;
    if (!map.fixed.empty()) sources[q].layers[0] = map.fixed * reflect;
    for (size_t k = 0; k < lamps.size(); ++k) {
      const cv::Mat1f& lamp = map.lamps[lamps[k]];
      if (!lamp.empty()) sources[q].layers[1 + k] = lamp * reflect;
    }
  }

  std::vector<HemicubeFace> faces = hemicubeFaces(std::max(4, options.hemicube_side / 2 * 2));
  Raster raster;
  std::vector<cv::Mat1f> gathered(layer_count);
  std::vector<double> sum(layer_count);
  for (size_t q = 0; q < quads.size(); ++q) {
    const Quad& quad = quads[q];
    FaceLightMap& map = (*maps)[q];
    if (quad.emission_cd_m2 > 0.0 || map.fixed.empty()) continue;
    const int nu = std::clamp(static_cast<int>(std::ceil(quad.edge_u.norm() / options.patch_m)), 1,
                              options.max_patches_side);
    const int nv = std::clamp(static_cast<int>(std::ceil(quad.edge_v.norm() / options.patch_m)), 1,
                              options.max_patches_side);
    for (auto& g : gathered) g = cv::Mat1f(nv, nu, 0.0f);
    const Eigen::Vector3d n = quad.normal();
    const Eigen::Vector3d a = quad.edge_u.normalized();
    const Eigen::Vector3d b = n.cross(a);
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const Eigen::Vector3d centre =
            quad.origin + (i + 0.5) / nu * quad.edge_u + (j + 0.5) / nv * quad.edge_v + 1e-3 * n;
        std::fill(sum.begin(), sum.end(), 0.0);
        for (int f = 0; f < 5; ++f) {
          HemicubeFace& face = faces[f];
          face.view.world_from_view.linear() = faceRotation(f, n, a, b);
          face.view.world_from_view.translation() = centre;
          rasterize(quads, face.view, &raster);
          for (int v = 0; v < face.view.height; ++v) {
            const short* ids = raster.quad.ptr<short>(v);
            const float* weights = face.weight.ptr<float>(v);
            for (int u = 0; u < face.view.width; ++u) {
              const int id = ids[u];
              if (id < 0 || static_cast<size_t>(id) == q) continue;  // sky: counted directly
              const Eigen::Vector3d st = raster.pixel_to_plane[id] * Eigen::Vector3d(u, v, 1.0);
              const double s = st.x() / st.z(), t = st.y() / st.z();
              for (size_t k = 0; k < layer_count; ++k) {
                const cv::Mat1f& layer = sources[id].layers[k];
                if (!layer.empty()) sum[k] += weights[u] * lookup(layer, s, t);
              }
            }
          }
        }
        for (size_t k = 0; k < layer_count; ++k) gathered[k](j, i) = static_cast<float>(sum[k]);
      }
    }
    // Patches to the light map's texels (bilinear; constant for one patch).
    cv::Mat1f up;
    cv::resize(gathered[0], up, map.fixed.size(), 0, 0, cv::INTER_LINEAR);
    map.fixed += up;
    for (size_t k = 0; k < lamps.size(); ++k) {
      double max_value = 0.0;
      cv::minMaxLoc(gathered[1 + k], nullptr, &max_value);
      if (max_value <= 0.0) continue;
      cv::resize(gathered[1 + k], up, map.fixed.size(), 0, 0, cv::INTER_LINEAR);
      cv::Mat1f& layer = map.lamps[lamps[k]];
      if (layer.empty()) layer = cv::Mat1f(map.fixed.size(), 0.0f);
      layer += up;
    }
  }
}

}  // namespace hdr_stereo::sim
