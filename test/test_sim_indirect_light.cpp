// One bounce of indirect light against the closed-form form factor, and the
// shipped scenes' stand-in ambients.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <string>

#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_renderer.h"

namespace hdr_stereo::sim {
namespace {

// Floor A (z = 0, 0..1 x 0..1, facing up) lit uniformly by an ambient light
// confined to it; wall B (x = 0, facing +x) shares its edge on the y axis.
const char* kCorner =
    "objects:\n"
    "  - {type: rectangle, name: floor, texture: {albedo: 0.6, contrast: 0},\n"
    "     origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
    "  - {type: rectangle, name: wall, texture: {albedo: 0.5, contrast: 0},\n"
    "     origin: [0, 0, 0], u: [0, 1, 0], v: [0, 0, 1]}\n"
    "lights:\n"
    "  - {type: ambient, illuminance_lux: 1000, region: {min: [0, 0, -0.01], max: [1, 1, 0.01]}}\n"
    "trajectory: {pose: {position: [3, 0.5, 0.5], yaw_deg: 180}}\n";

TEST(IndirectLight, FaceNextToALitOneGetsTheFormFactorShare) {
  RendererOptions options;
  options.indirect_light = true;
  options.indirect.patch_m = 0.1;
  SceneRenderer renderer(parseScene(kCorner, "corner.yaml"), options);
  SceneRenderer direct_only(parseScene(kCorner, "corner.yaml"));
  ASSERT_EQ(renderer.scene().quads.size(), 2u);
  // Direct light: the wall gets none, the floor 1000 lux.
  EXPECT_EQ(cv::mean(direct_only.lightMap(1).fixed)[0], 0.0);
  // Wall irradiance = floor exitance x F(wall -> floor); F = 0.20004 for two
  // unit squares at 90 degrees sharing an edge; exitance = albedo x E.
  const double expected = 0.6 * 1000.0 * 0.20004;
  EXPECT_NEAR(cv::mean(renderer.lightMap(1).fixed)[0], expected, 0.03 * expected);
  // Nearer the shared edge, more: the bottom row of the wall's map (v along z).
  const cv::Mat1f& wall = renderer.lightMap(1).fixed;
  EXPECT_GT(cv::mean(wall.row(0))[0], 2.0 * cv::mean(wall.row(wall.rows - 1))[0]);
  // The floor gets the wall's bounce of its own light in return (second
  // order) only in later bounces: one bounce leaves it at its direct 1000 lux
  // plus nothing from the unlit wall.
  EXPECT_NEAR(cv::mean(renderer.lightMap(0).fixed)[0], 1000.0, 1.0);
}

TEST(IndirectLight, OccludedFacesGetNothing) {
  // Behind the wall (made two-sided, so that it blocks from both sides), a
  // face looking at the lit floor through it.
  std::string yaml = kCorner;
  yaml.replace(yaml.find("u: [0, 1, 0], v: [0, 0, 1]}"), 27,
               "u: [0, 1, 0], v: [0, 0, 1], two_sided: true}");
  yaml.replace(yaml.find("lights:"), 0,
               "  - {type: rectangle, name: hidden, texture: {albedo: 0.5, contrast: 0},\n"
               "     origin: [-0.5, 0, 0], u: [0, 1, 0], v: [0, 0, 1]}\n");
  RendererOptions options;
  options.indirect_light = true;
  SceneRenderer renderer(parseScene(yaml, "hidden.yaml"), options);
  auto hidden = [](const SceneRenderer& r) {
    for (size_t i = 0; i < r.scene().quads.size(); ++i) {
      if (r.scene().quads[i].name == "hidden") return cv::mean(r.lightMap(i).fixed)[0];
    }
    ADD_FAILURE() << "no face 'hidden'";
    return -1.0;
  };
  EXPECT_EQ(hidden(renderer), 0.0);
  // Without the wall it would get ~F x exitance (the floor 0.5..1.5 m away).
  yaml.replace(yaml.find(", two_sided: true"), 17, "");
  yaml.replace(yaml.find("origin: [0, 0, 0], u: [0, 1, 0]"), 31,
               "origin: [0, 5, 0], u: [0, 1, 0]");  // the wall moved aside
  SceneRenderer open(parseScene(yaml, "open.yaml"), options);
  EXPECT_GT(hidden(open), 10.0);
}

TEST(IndirectLight, ReplacesTheStandInAmbients) {
  const std::string path = shippedScenesDirectory() + "/shed_drive.yaml";
  const Scene scene = loadSceneFile(path);
  int stand_ins = 0;
  for (const auto& light : scene.lights) stand_ins += light.stands_in_for_bounce ? 1 : 0;
  EXPECT_GE(stand_ins, 1) << "shed_bounce is marked bounce: true";
  RendererOptions options;
  options.indirect_light = true;
  SceneRenderer renderer(scene, options);
  for (const auto& light : renderer.scene().lights) {
    if (light.stands_in_for_bounce) {
      EXPECT_EQ(light.illuminance_lux, 0.0) << light.name;
    }
  }
}

}  // namespace
}  // namespace hdr_stereo::sim
