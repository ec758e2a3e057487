#pragma once

// Renders what an eye sees: scene luminance [cd/m^2] per pixel, and depth.
// Per face, albedo x irradiance is combined once into a mip-mapped luminance
// texture (again only when a lamp switches), so a frame costs a z-buffer pass
// over the faces plus one texture lookup per pixel.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/sim/indirect_light.h"
#include "hdr_stereo/sim/light_maps.h"
#include "hdr_stereo/sim/rasterizer.h"
#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

// How much of the real world's light and surfaces a scene is rendered with;
// the defaults render the scene file as the ideal simulator did.
struct RendererOptions {
  // One bounce of indirect light into the light maps (indirect_light.h); the
  // ambient lights marked `bounce: true`, which stood in for it, are dropped.
  bool indirect_light = false;
  IndirectLightOptions indirect;
  // Textures use their `realistic_contrast` where the scene file gives one
  // (painted walls, roofs: weakly textured), else their `contrast`.
  bool weak_textures = false;
  // Lamps flicker with their `flicker_hz` and `flicker_depth`, averaged over
  // the shutter set by setExposureInterval(); off: every lamp steady.
  bool flicker = false;
  // Materials with `specular` > 0 add their specular lobe (sun and lamps),
  // seen from each render's own camera centre; off: every surface Lambertian.
  bool gloss = false;
};

// Mean of 1 + depth x cos(2 pi hz t) over [start_s, start_s + shutter_s]
// (shutter_s 0: its value at start_s): the light a flickering lamp gives a
// frame relative to its mean output.
double flickerFactor(double hz, double depth, double start_s, double shutter_s);

class SceneRenderer {
 public:
  // Precomputes textures and light maps; throws SceneError on unreadable images.
  explicit SceneRenderer(Scene scene, const RendererOptions& options = RendererOptions());

  const Scene& scene() const { return scene_; }
  const RendererOptions& options() const { return options_; }
  // The light map of quad `index` (irradiance [lux]), for tests and tools.
  const FaceLightMap& lightMap(size_t index) const { return light_maps_[index]; }

  // Replaces the on/off schedule of the lamp called `lamp` (empty: always on).
  // False when the scene has no such lamp.
  bool setLampSchedule(const std::string& lamp, const std::vector<LampInterval>& schedule);
  // Sets the scene time, switching lamps by their schedules.
  void setTime(double time_s);
  double time() const { return time_s_; }
  // The shutter interval the next renders integrate the lamps' flicker over
  // (with RendererOptions::flicker; else nothing changes). Set per eye, as the
  // eyes' shutters can differ.
  void setExposureInterval(double start_s, double shutter_s);

  // Luminance seen by a pinhole eye at world_from_camera (optical frame) and,
  // when `depth` is given, z of the visible surface [m] (+inf where none).
  void render(const Eigen::Isometry3d& world_from_camera, const StereoCameraModel& model,
              cv::Mat1f* luminance, cv::Mat1f* depth = nullptr);
  // Sum of the luminance images render() gives at each of `world_from_cameras`
  // (motion blur's sub-poses), added in their order pixel by pixel, so equal
  // bit for bit to adding the renders one by one; where `rendered` (empty, or
  // one entry per pose) holds an image, that is added instead of rendering
  // the pose. Faster than separate renders: it shades row by row through all
  // poses, and nearby poses read the same texels.
  void renderSum(const std::vector<Eigen::Isometry3d>& world_from_cameras,
                 const std::vector<const cv::Mat1f*>& rendered, const StereoCameraModel& model,
                 cv::Mat1f* sum);

 public:
  // One mip level as the per-pixel lookup reads it: no indirection through
  // cv::Mat's header, which costs the shading a chain of dependent loads.
  struct MipView {
    const float* data;
    size_t stride;       // floats per row
    float cols, rows;    // as floats, as the lookup scales by them
    float max_x, max_y;  // cols - 1.001, rows - 1.001: clamp for the 2x2 lookup
  };

 private:
  struct Surface {
    cv::Mat1f albedo;
    std::vector<cv::Mat1f> mips;  // luminance [cd/m^2], level 0 = albedo resolution
    std::vector<MipView> views;   // of `mips`, for the per-pixel lookup
    double texel_m = 0.0;         // level-0 texel size (larger axis) [m]
    // Flicker: `mips` = steady + sum over groups g of factor_g x modulated[g],
    // steady with every lamp at its mean output; empty without flicker.
    std::vector<cv::Mat1f> steady;
    std::vector<std::vector<cv::Mat1f>> modulated;  // per flicker group, like mips
  };
  // Gloss of a face: its lobe and the lights of its specular highlights.
  struct GlossLight {
    size_t light;      // index in scene().lights
    bool directional;  // sun: `direction` towards it; lamp: `position`
    Eigen::Vector3f direction, position;
    cv::Mat1f irradiance;  // direct [lux] over the face (light map resolution)
    int flicker_group;     // -1: steady
    float flicker_depth;
  };
  struct Gloss {
    Eigen::Vector3f origin, edge_u, edge_v, normal;
    float lobe_scale;  // specular x (shininess + 8) / (8 pi)
    float shininess;
    float min_cos;  // (n.h)^shininess below 1e-3 is not added
    std::vector<GlossLight> lights;
  };
  void combine(size_t index);
  void applyFlicker(size_t index);
  float specular(const Gloss& gloss, const Eigen::Vector3f& eye_centre, float s, float t) const;
  // One eye's visibility (in `raster`) and per-face texture mapping.
  struct FaceView {
    float h[9];  // pixel -> plane homography
    float mip_per_z;
    int max_level;
    const MipView* levels;  // the face's mips
    const Gloss* gloss;     // nullptr: matt (or gloss off)
  };
  struct Eye {
    const Raster* raster = nullptr;
    std::vector<FaceView> faces;
    Eigen::Vector3d up;      // world z of the optical frame's axes, for the sky
    Eigen::Vector3f centre;  // the eye's optical centre in the world, for gloss
  };
  Eye prepareEye(const Eigen::Isometry3d& world_from_camera, const StereoCameraModel& model,
                 Raster* raster) const;
  // Luminance (and z, when z_out) of image row v.
  void shadeRow(const Eye& eye, const StereoCameraModel& model, int v, float* out,
                float* z_out) const;

  Scene scene_;
  RendererOptions options_;
  std::vector<FaceLightMap> light_maps_;
  std::vector<Surface> surfaces_;
  std::vector<bool> lamp_on_;
  double time_s_ = 0.0;
  // Flicker groups: lamps of one frequency, and their factor for the shutter.
  std::vector<double> flicker_hz_;
  std::vector<double> flicker_factor_;
  std::vector<int> flicker_group_;  // per light: its group, -1 steady
  std::vector<Gloss> gloss_;        // per face with gloss
  std::vector<int> gloss_index_;    // per face: into gloss_, -1 matt
  int sky_ = -1;                    // index of the sky light, -1 when none
  Raster raster_;                   // scratch
  std::vector<Raster> sub_pose_rasters_;
};

}  // namespace hdr_stereo::sim
