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

namespace hdr_stereo {
namespace sim {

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
};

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

  // Luminance seen by a pinhole eye at world_from_camera (optical frame) and,
  // when `depth` is given, z of the visible surface [m] (+inf where none).
  void render(const Eigen::Isometry3d& world_from_camera, const StereoCameraModel& model,
              cv::Mat1f* luminance, cv::Mat1f* depth = nullptr);

 private:
  struct Surface {
    cv::Mat1f albedo;
    std::vector<cv::Mat1f> mips;  // luminance [cd/m^2], level 0 = albedo resolution
    double texel_m = 0.0;         // level-0 texel size (larger axis) [m]
  };
  void combine(size_t index);

  Scene scene_;
  RendererOptions options_;
  std::vector<FaceLightMap> light_maps_;
  std::vector<Surface> surfaces_;
  std::vector<bool> lamp_on_;
  double time_s_ = 0.0;
  int sky_ = -1;   // index of the sky light, -1 when none
  Raster raster_;  // scratch
};

}  // namespace sim
}  // namespace hdr_stereo
