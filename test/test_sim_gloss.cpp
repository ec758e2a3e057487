// Glossy materials: a specular lobe seen from each eye's own centre, so the
// eyes see a highlight in different places on a glossy surface and alike on a
// matt one; its peak against the closed form of the normalised lobe.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace hdr_stereo::sim {
namespace {

constexpr double kSpecular = 0.04, kShininess = 200.0, kLampCd = 2000.0;

// A wall 3 m ahead (x = 3, facing the camera): glossy for y > 0 (the left
// half of the image), matt for y < 0; a lamp beside the camera, half a metre
// to its left, lights both.
std::string wallScene() {
  return "objects:\n"
         "  - {type: rectangle, name: glossy, origin: [3, 1.5, 0], u: [0, -1.5, 0], "
         "v: [0, 0, 2],\n"
         "     texture: {albedo: 0.1, contrast: 0, specular: " +
         std::to_string(kSpecular) + ", shininess: " + std::to_string(kShininess) +
         "}}\n"
         "  - {type: rectangle, name: matt, origin: [3, 0, 0], u: [0, -1.5, 0], v: [0, 0, 2],\n"
         "     texture: {albedo: 0.1, contrast: 0}}\n"
         "lights:\n"
         "  - {type: lamp, name: lamp, position: [0, 0.5, 1], intensity_cd: " +
         std::to_string(kLampCd) +
         "}\n"
         "trajectory: {pose: {position: [0, 0, 1], yaw_deg: 0}}\n";
}

struct Pair {
  cv::Mat1f left, right;
};

Pair renderPair(bool gloss) {
  RendererOptions options;
  options.gloss = gloss;
  SceneRenderer renderer(parseScene(wallScene(), "wall.yaml"), options);
  const StereoCameraModel model = StereoCameraModel::reference(640, 480);
  const Eigen::Isometry3d left = renderer.scene().trajectory.worldFromCamera(0.0);
  const Eigen::Isometry3d right = left * Eigen::Translation3d(model.baseline_m, 0.0, 0.0);
  Pair pair;
  renderer.render(left, model, &pair.left);
  renderer.render(right, model, &pair.right);
  return pair;
}

// Largest relative difference between what the left eye sees at column u and
// the right eye at u - 40 (the wall's disparity: fx B / 3 m = 40 px), over
// the image rows and the columns [u0, u1) of the left image.
double eyesApart(const Pair& pair, int u0, int u1) {
  double worst = 0.0;
  for (int v = 20; v < pair.left.rows - 20; ++v) {
    for (int u = u0; u < u1; ++u) {
      const double l = pair.left(v, u), r = pair.right(v, u - 40);
      worst = std::max(worst, std::abs(l - r) / std::max(l, r));
    }
  }
  return worst;
}

TEST(SimGloss, TheEyesSeeAHighlightApartOnAGlossySurfaceAndAlikeOnAMattOne) {
  const Pair glossy = renderPair(true);
  const Pair matt = renderPair(false);
  // Image columns: the glossy half left of the centre (x = 319.5), the matt
  // half right of it; 50 px kept off the seam and the image edge.
  const double glossy_apart = eyesApart(glossy, 90, 270);
  EXPECT_GT(glossy_apart, 0.05);
  EXPECT_LT(eyesApart(glossy, 370, 590), 1e-3);  // the matt half, gloss on
  EXPECT_LT(eyesApart(matt, 90, 270), 1e-3);     // the glossy half, gloss off
  EXPECT_LT(eyesApart(matt, 370, 590), 1e-3);
  // The highlight's peak: at the mirror point (y = 0.25 m, z = 1 m), where
  // n.h = 1, the lobe adds specular x (shininess + 8) / (8 pi) x E.
  const double lamp_to_wall = std::hypot(3.0, 0.25);
  const double irradiance = kLampCd * (3.0 / lamp_to_wall) / (lamp_to_wall * lamp_to_wall);
  const double expected = kSpecular * (kShininess + 8.0) / (8.0 * M_PI) * irradiance;
  const cv::Mat1f added = glossy.left - matt.left;
  double peak = 0.0;
  cv::Point at;
  cv::minMaxLoc(added, nullptr, &peak, nullptr, &at);
  EXPECT_NEAR(peak, expected, 0.03 * expected);
  // fx x 0.25 / 3 = 111 px left of the centre, on the centre row.
  EXPECT_NEAR(at.x, 319.5 - 1333.33 * 0.25 / 3.0, 2.0);
  EXPECT_NEAR(at.y, 239.5, 2.0);
}

}  // namespace
}  // namespace hdr_stereo::sim
