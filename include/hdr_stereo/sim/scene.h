#pragma once

// A simulated scene as the renderer sees it: textured one-sided quads, lights
// and a camera trajectory. Scene files (scene_file.h) are parsed into this;
// boxes and two-sided rectangles become several quads. World frame: x forward,
// y left, z up [m]. Photometric units: illuminance [lux], luminance [cd/m^2],
// lamp intensity [cd].

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "hdr_stereo/sim/trajectory.h"

namespace hdr_stereo::sim {

// How a surface's albedo varies: fractal value noise, or a grey image.
struct TextureSpec {
  enum class Kind { kProcedural, kImage };
  Kind kind = Kind::kProcedural;
  double albedo = 0.5;    // mean reflectance, 0..1
  double contrast = 0.5;  // relative amplitude of the variation, 0..0.95
  // Contrast when rendered with weak textures (RendererOptions); < 0: contrast.
  double realistic_contrast = -1.0;
  double scale_m = 0.1;      // size of the coarsest texture feature [m]
  std::string image_path;    // kImage: grey image stretched over the face
  cv::Size image_size;       // kImage: its size from its header, read at parse time
  double albedo_min = 0.05;  // kImage: reflectance of black
  double albedo_max = 0.9;   // kImage: reflectance of white
  // Gloss (rendered with RendererOptions::gloss): a normalised Blinn-Phong
  // lobe of this albedo and exponent on top of the Lambertian reflection, lit
  // by the sun and the lamps, seen from each eye's own centre. 0: matt.
  double specular = 0.0;   // 0..1
  double shininess = 1.0;  // >= 1
};

// One planar, one-sided face: points origin + s*edge_u + t*edge_v, s,t in [0,1],
// seen from the side of its normal edge_u x edge_v.
struct Quad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d edge_u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d edge_v = Eigen::Vector3d::UnitY();
  TextureSpec texture;
  double texel_m = 0.0;         // texture resolution; 0: from the texture scale
  double emission_cd_m2 = 0.0;  // > 0: an emitter of this mean luminance, not lit
  uint32_t texture_seed = 0;    // procedural textures differ per face
  std::string name;             // of the scene object it came from

  Eigen::Vector3d normal() const { return edge_u.cross(edge_v).normalized(); }
};

// On/off intervals of a lamp in scene time: on during [on_s, off_s).
struct LampInterval {
  double on_s = 0.0;
  double off_s = 0.0;
};

struct Light {
  enum class Kind { kSun, kSky, kAmbient, kLamp };
  Kind kind = Kind::kAmbient;
  std::string name;
  double illuminance_lux = 0.0;  // sun: on a surface facing it; sky: on an open
                                 // horizontal surface; ambient: on any surface
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // sun: towards the sun;
                                                         // lamp: beam axis (unit)
  // Sky: luminance of the sky seen by the camera at the zenith and horizon.
  double zenith_cd_m2 = 0.0;
  double horizon_cd_m2 = 0.0;
  int sky_directions = 24;  // directions sampled for sky shadows
  // Ambient: stands in for indirect light (dropped when the renderer
  // computes the bounce, RendererOptions::indirect_light).
  bool stands_in_for_bounce = false;
  // Ambient: only inside this box when region is set.
  bool has_region = false;
  Eigen::Vector3d region_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d region_max = Eigen::Vector3d::Zero();
  // Lamp: a point source, optionally a spot.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double intensity_cd = 0.0;
  double cone_deg = 180.0;   // half angle of full intensity (180: omnidirectional)
  double falloff_deg = 0.0;  // width of the fade to zero outside the cone
  double range_m = 0.0;      // lamp light is ignored beyond this (0: unlimited)
  // Empty: always on.
  std::vector<LampInterval> schedule;
  // Lamp: mains flicker (rendered with RendererOptions::flicker): the light
  // output is intensity x (1 + flicker_depth x cos(2 pi flicker_hz t)), t in
  // scene time, averaged over each frame's shutter. 0 Hz or depth 0: steady.
  double flicker_hz = 0.0;
  double flicker_depth = 0.0;  // (max - min) / (max + min), 0..1

  bool isOnAt(double time_s) const;
};

struct Scene {
  std::string name;
  std::string source_path;  // the file it was loaded from
  std::vector<Quad> quads;
  std::vector<Light> lights;
  Trajectory trajectory;
  double frame_rate_hz = 25.0;
  double background_cd_m2 = 0.0;   // luminance where no surface and no sky is hit
  double lightmap_texel_m = 0.05;  // resolution of the precomputed irradiance
  double max_range_m = 0.0;        // surfaces beyond are not drawn (0: unlimited)

  // Index of the lamp called `name`, or -1.
  int findLamp(const std::string& name) const;
};

}  // namespace hdr_stereo::sim
