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
#include "hdr_stereo/sim/light_maps.h"
#include "hdr_stereo/sim/rasterizer.h"
#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo {
namespace sim {

class SceneRenderer {
 public:
  // Precomputes textures and light maps; throws SceneError on unreadable images.
  explicit SceneRenderer(Scene scene);

  const Scene& scene() const { return scene_; }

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
  std::vector<FaceLightMap> light_maps_;
  std::vector<Surface> surfaces_;
  std::vector<bool> lamp_on_;
  double time_s_ = 0.0;
  int sky_ = -1;   // index of the sky light, -1 when none
  Raster raster_;  // scratch
};

}  // namespace sim
}  // namespace hdr_stereo
