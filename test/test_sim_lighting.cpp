// Lighting of the simulator against closed-form values: the sun's cast
// shadow, sky occlusion and a lamp's inverse-square and cosine falloff.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace hdr_stereo::sim {
namespace {

// A camera `height` m above the origin looking straight down (view +-5.4 m
// in x, +-7.2 m in y at 30 m); luminance of
// the ground at world (x, y), which must be in view.
class TopDown {
 public:
  explicit TopDown(const std::string& yaml, double height = 30.0)
      : renderer_(parseScene(yaml + "trajectory: {pose: {position: [0, 0, " +
                                 std::to_string(height) + "], pitch_deg: 90}}\n",
                             "lighting.yaml")),
        model_(StereoCameraModel::reference()) {
    pose_ = renderer_.scene().trajectory.worldFromCamera(0.0);
    renderer_.render(pose_, model_, &luminance_);
  }
  double at(double x, double y) const {
    const Eigen::Vector2d pixel = model_.project(pose_.inverse() * Eigen::Vector3d(x, y, 0.0));
    const int u = static_cast<int>(std::lround(pixel.x()));
    const int v = static_cast<int>(std::lround(pixel.y()));
    if (u < 0 || v < 0 || u >= luminance_.cols || v >= luminance_.rows) {
      ADD_FAILURE() << "(" << x << ", " << y << ") is out of view";
      return std::nan("");
    }
    return luminance_(v, u);
  }
  SceneRenderer& renderer() { return renderer_; }

 private:
  SceneRenderer renderer_;
  StereoCameraModel model_;
  Eigen::Isometry3d pose_;
  cv::Mat1f luminance_;
};

const char* kGround =
    "objects:\n"
    "  - {type: rectangle, texture: {albedo: 0.5, contrast: 0}, origin: [-20, -20, 0],\n"
    "     u: [40, 0, 0], v: [0, 40, 0]}\n";

TEST(Lighting, SunCastsAShadowTheSkyStillLights) {
  TopDown scene(std::string(kGround) +
                "  - {type: box, texture: {albedo: 0.5, contrast: 0}, center: [0, 0, 1],\n"
                "     size: [1, 1, 2]}\n"
                "lights:\n"
                "  - {type: sun, azimuth_deg: 0, elevation_deg: 45, illuminance_lux: 50000}\n"
                "  - {type: sky, illuminance_lux: 10000}\n");
  const double sunlit = scene.at(3.0, 0.5), shadowed = scene.at(-1.5, 0.0);
  const double sun_on_ground = 50000 * std::sin(M_PI / 4);
  // Sunlit: sun plus nearly all the sky (the box hides a little of it).
  EXPECT_NEAR(sunlit, 0.5 * (sun_on_ground + 10000) / M_PI, 0.03 * sunlit);
  // Shadowed (the box's shadow falls towards -x): only the sky, less what the box hides.
  EXPECT_LT(shadowed, 0.5 * 10000 / M_PI * 1.001);
  EXPECT_GT(shadowed, 0.5 * 10000 / M_PI * 0.6);
}

TEST(Lighting, ClosedRoomIsDarkToTheSky) {
  TopDown scene(std::string(kGround) +
                    "  - {type: box, texture: {albedo: 0.5, contrast: 0}, center: [0, 0, 1],\n"
                    "     size: [2, 2, 2], omit: [+z, -z]}\n"  // walls, no roof: an open pit
                    "lights:\n"
                    "  - {type: sky, illuminance_lux: 10000}\n",
                30.0);
  // Inside the walls the sky is seen only through the open top: much darker
  // than the open ground, but not black.
  const double open = scene.at(4.0, 6.0), inside = scene.at(0.0, 0.0);
  EXPECT_NEAR(open, 0.5 * 10000 / M_PI, 0.03 * open);
  EXPECT_LT(inside, 0.7 * open);
  EXPECT_GT(inside, 0.1 * open);
}

TEST(Lighting, LampFallsOffWithDistanceSquaredAndCosine) {
  TopDown scene(std::string(kGround) +
                "lights:\n"
                "  - {type: lamp, name: bulb, position: [0, 0, 2], intensity_cd: 1000}\n");
  const double below = scene.at(0.0, 0.0), aside = scene.at(2.0, 0.0);
  EXPECT_NEAR(below, 0.5 * (1000.0 / 4.0) / M_PI, 0.02 * below);
  const double r2 = 8.0, cosine = 2.0 / std::sqrt(8.0);
  EXPECT_NEAR(aside, 0.5 * (1000.0 * cosine / r2) / M_PI, 0.02 * aside);
  // Switching the lamp off through its schedule leaves the ground black.
  ASSERT_TRUE(scene.renderer().setLampSchedule("bulb", {{0.0, 0.0}}));
  cv::Mat1f luminance;
  scene.renderer().render(scene.renderer().scene().trajectory.worldFromCamera(0.0),
                          StereoCameraModel::reference(), &luminance);
  double lo, hi;
  cv::minMaxLoc(luminance, &lo, &hi);
  EXPECT_EQ(hi, 0.0);
}

}  // namespace
}  // namespace hdr_stereo::sim
