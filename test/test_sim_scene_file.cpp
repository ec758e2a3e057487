// Scene files: every shipped scene loads; errors name the file and the line.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/sim/scene_memory.h"
#include "hdr_stereo/sim/surface_texture.h"

namespace hdr_stereo::sim {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseScene(yaml, "bad.yaml");
  } catch (const SceneError& error) {
    return error.what();
  }
  return "";
}

const char* kMinimal =
    "objects:\n"
    "  - {type: rectangle, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
    "trajectory:\n"
    "  pose: {position: [0, 0, 1]}\n";

TEST(SceneFile, ShippedScenesLoad) {
  for (const char* name : {"corner_lamp", "shed_drive", "shadow_obstacle", "loading_dock",
                           "indoor_outdoor_indoor", "industrial_street", "underpass"}) {
    const Scene scene = loadSceneFile(shippedScenesDirectory() + "/" + name + ".yaml");
    EXPECT_EQ(scene.name, name);
    EXPECT_FALSE(scene.quads.empty()) << name;
    EXPECT_FALSE(scene.lights.empty()) << name;
    EXPECT_DOUBLE_EQ(scene.frame_rate_hz, 25.0);
  }
}

TEST(SceneFile, VehicleRunsHaveThePapersDistances) {
  // Table II: runs 1..6 drove 13.1, 4.2, 16.9, 24.2, 53.4 and 38.4 m.
  const std::pair<const char*, double> runs[] = {
      {"shed_drive", 13.1},        {"shadow_obstacle", 4.2},
      {"loading_dock", 16.9},      {"indoor_outdoor_indoor", 24.2},
      {"industrial_street", 53.4}, {"underpass", 38.4}};
  for (const auto& [name, metres] : runs) {
    const Scene scene = loadSceneFile(shippedScenesDirectory() + "/" + name + ".yaml");
    EXPECT_NEAR(scene.trajectory.length(), metres, 0.05) << name;
    EXPECT_GT(scene.trajectory.duration(), 0.0) << name;
  }
}

TEST(SceneFile, BoxBecomesSixOutwardFaces) {
  const Scene scene = parseScene(
      "objects:\n"
      "  - {type: box, center: [1, 2, 3], size: [2, 4, 6]}\n"
      "trajectory: {pose: {position: [0, 0, 0]}}\n",
      "box.yaml");
  ASSERT_EQ(scene.quads.size(), 6u);
  for (const Quad& q : scene.quads) {
    const Eigen::Vector3d centre = q.origin + 0.5 * (q.edge_u + q.edge_v);
    EXPECT_GT(q.normal().dot(centre - Eigen::Vector3d(1, 2, 3)), 0.0) << q.name;
  }
}

TEST(SceneFile, MissingFileNamesIt) {
  try {
    loadSceneFile("/no/such/scene.yaml");
    FAIL();
  } catch (const SceneError& error) {
    EXPECT_NE(std::string(error.what()).find("/no/such/scene.yaml"), std::string::npos);
  }
}

TEST(SceneFile, MinimalSceneParses) {
  EXPECT_EQ(errorOf(kMinimal), "");
}

TEST(SceneFile, UnknownKeyNamesFileLineAndKey) {
  const std::string error = errorOf(
      "objects:\n"
      "  - {type: rectangle, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0],\n"
      "     colour: red}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(error.find("bad.yaml:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("colour"), std::string::npos) << error;
}

TEST(SceneFile, OutOfRangeValueNamesLineAndRange) {
  const std::string error = errorOf(
      "objects:\n"
      "  - {type: rectangle, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
      "lights:\n"
      "  - {type: sun, elevation_deg: 120, illuminance_lux: 1000}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(error.find("bad.yaml:4:"), std::string::npos) << error;
  EXPECT_NE(error.find("elevation_deg"), std::string::npos) << error;
}

TEST(SceneFile, RealismKeysAreReadAndChecked) {
  const Scene scene = parseScene(
      "materials:\n"
      "  wall: {albedo: 0.4, contrast: 0.4, realistic_contrast: 0.03}\n"
      "objects:\n"
      "  - {type: rectangle, texture: wall, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
      "  - {type: rectangle, origin: [0, 0, 1], u: [1, 0, 0], v: [0, 1, 0]}\n"
      "lights:\n"
      "  - {type: ambient, illuminance_lux: 5, bounce: true}\n"
      "  - {type: ambient, illuminance_lux: 50}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n",
      "realism.yaml");
  EXPECT_DOUBLE_EQ(scene.quads[0].texture.realistic_contrast, 0.03);
  EXPECT_DOUBLE_EQ(scene.quads[0].texture.contrast, 0.4);
  EXPECT_LT(scene.quads[1].texture.realistic_contrast, 0.0);  // not given: contrast
  EXPECT_TRUE(scene.lights[0].stands_in_for_bounce);
  EXPECT_FALSE(scene.lights[1].stands_in_for_bounce);
  const std::string range = errorOf(
      "objects:\n"
      "  - {type: rectangle, texture: {realistic_contrast: 2}, origin: [0, 0, 0],\n"
      "     u: [1, 0, 0], v: [0, 1, 0]}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(range.find("bad.yaml:2:"), std::string::npos) << range;
  EXPECT_NE(range.find("realistic_contrast"), std::string::npos) << range;
  const std::string flag = errorOf(
      std::string(kMinimal) + "lights:\n  - {type: ambient, illuminance_lux: 5, bounce: maybe}\n");
  EXPECT_NE(flag.find("'bounce' must be true or false"), std::string::npos) << flag;
}

TEST(SceneFile, FlickerAndGlossAreReadAndChecked) {
  const Scene scene = parseScene(
      "materials:\n"
      "  paint: {albedo: 0.35, specular: 0.04, shininess: 30}\n"
      "objects:\n"
      "  - {type: rectangle, texture: paint, origin: [0, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
      "lights:\n"
      "  - {type: lamp, position: [0, 0, 2], intensity_cd: 100, flicker_hz: 100,\n"
      "     flicker_depth: 0.35}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n",
      "gloss.yaml");
  EXPECT_DOUBLE_EQ(scene.quads[0].texture.specular, 0.04);
  EXPECT_DOUBLE_EQ(scene.quads[0].texture.shininess, 30.0);
  EXPECT_DOUBLE_EQ(scene.lights[0].flicker_hz, 100.0);
  EXPECT_DOUBLE_EQ(scene.lights[0].flicker_depth, 0.35);
  // Each bad value: the file and line, the field, its value and its range.
  const std::string lamp =
      std::string(kMinimal) + "lights:\n  - {type: lamp, position: [0, 0, 2], intensity_cd: 1, ";
  const std::string depth = errorOf(lamp + "flicker_hz: 100, flicker_depth: 1.5}\n");
  EXPECT_NE(depth.find("bad.yaml:6:"), std::string::npos) << depth;
  EXPECT_NE(depth.find("'flicker_depth' = 1.5 is outside [0, 1]"), std::string::npos) << depth;
  const std::string hz = errorOf(lamp + "flicker_hz: -50, flicker_depth: 0.3}\n");
  EXPECT_NE(hz.find("'flicker_hz' = -50 is outside [0, 1000]"), std::string::npos) << hz;
  const std::string shininess = errorOf(
      "objects:\n"
      "  - {type: rectangle, texture: {specular: 0.04, shininess: 0.5}, origin: [0, 0, 0],\n"
      "     u: [1, 0, 0], v: [0, 1, 0]}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(shininess.find("bad.yaml:2:"), std::string::npos) << shininess;
  EXPECT_NE(shininess.find("'shininess' = 0.5 is outside [1, 10000]"), std::string::npos)
      << shininess;
  const std::string specular = errorOf(
      "objects:\n"
      "  - {type: rectangle, texture: {specular: 1.2}, origin: [0, 0, 0],\n"
      "     u: [1, 0, 0], v: [0, 1, 0]}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(specular.find("'specular' = 1.2 is outside [0, 1]"), std::string::npos) << specular;
}

TEST(SceneFile, BadYamlNamesLine) {
  const std::string error = errorOf("objects:\n  - {type: box\ntrajectory: [\n");
  EXPECT_EQ(error.rfind("bad.yaml:", 0), 0u) << error;
}

TEST(SceneFile, MissingTrajectoryAndUnknownTypesAreErrors) {
  EXPECT_NE(errorOf("objects: []\n").find("trajectory"), std::string::npos);
  EXPECT_NE(errorOf("objects:\n  - {type: sphere}\ntrajectory: {pose: {position: [0,0,0]}}\n")
                .find("bad.yaml:2:"),
            std::string::npos);
  EXPECT_NE(errorOf("objects:\n  - {type: rectangle, origin: [0,0,0], u: [1,0,0], v: [2,0,0]}\n"
                    "trajectory: {pose: {position: [0,0,0]}}\n")
                .find("parallel"),
            std::string::npos);
}

// A duplicate key was once accepted (YAML keeps one silently).
TEST(SceneFile, DuplicateKeysAreErrors) {
  const std::string top =
      errorOf(std::string(kMinimal) + "trajectory: {pose: {position: [5, 0, 1]}}\n");
  EXPECT_NE(top.find("duplicate key 'trajectory'"), std::string::npos) << top;
  EXPECT_NE(top.find("bad.yaml:5:"), std::string::npos) << top;
  const std::string inner = errorOf(
      "objects:\n"
      "  - {type: rectangle, origin: [0, 0, 0], origin: [1, 0, 0], u: [1, 0, 0], v: [0, 1, 0]}\n"
      "trajectory: {pose: {position: [0, 0, 1]}}\n");
  EXPECT_NE(inner.find("duplicate key 'origin'"), std::string::npos) << inner;
  const std::string material =
      errorOf("materials: {brick: {albedo: 0.3}, brick: {albedo: 0.5}}\n" + std::string(kMinimal));
  EXPECT_NE(material.find("duplicate key 'brick'"), std::string::npos) << material;
}

// A face-count bound that holds before any object is parsed, and a file-size
// bound before YAML parsing (a 100000-object file took 8 s and 1 GB to refuse).
TEST(SceneFile, HugeObjectListsAreRefusedBeforeParsingThem) {
  std::string many = "objects:\n";
  for (int i = 0; i < 40000; ++i) many += "- {type: box}\n";
  many += "trajectory: {pose: {position: [0, 0, 1]}}\n";
  const std::string count = errorOf(many);
  EXPECT_NE(count.find("40000 objects, more than 32767 faces"), std::string::npos) << count;
  std::string big = "objects:\n";
  while (big.size() <= (1u << 20)) {
    big += "- {type: box, center: [0, 0, 0], size: [1, 1, 1], name: padding_padding}\n";
  }
  const std::string size = errorOf(big);
  EXPECT_NE(size.find("a scene file may have"), std::string::npos) << size;
}

// Ten 40 x 40 m faces at texel_m 0.004 took 1.6 GB and 58 s; the
// estimate refuses them at parse time, naming the estimate and the budget.
TEST(SceneMemory, HugeTexturesAreRefusedWithTheEstimate) {
  std::string yaml = "objects:\n";
  for (int i = 0; i < 10; ++i) {
    yaml += "  - {type: rectangle, origin: [0, 0, " + std::to_string(i) +
            "], u: [40, 0, 0], v: [0, 40, 0], texel_m: 0.004}\n";
  }
  yaml += "trajectory: {pose: {position: [0, 0, 1]}}\n";
  const std::string error = errorOf(yaml);
  EXPECT_NE(error.find("estimated"), std::string::npos) << error;
  EXPECT_NE(error.find("budget of 1024 MiB"), std::string::npos) << error;
  // The estimate grows with the texels: 4096^2 floats, x (1 + 4/3) per face at least.
  const Scene one = parseScene(
      "objects:\n  - {type: rectangle, origin: [0, 0, 0], u: [40, 0, 0], v: [0, 40, 0],"
      " texel_m: 0.004}\ntrajectory: {pose: {position: [0, 0, 1]}}\n",
      "one.yaml");
  EXPECT_GE(estimateSceneMemoryBytes(one), std::size_t{4096} * 4096 * 4 * 7 / 3);
}

// A scene with one face textured by the image at `path`.
std::string imageScene(const std::string& path) {
  return "objects:\n  - {type: rectangle, origin: [0, 0, 0], u: [2, 0, 0], v: [0, 2, 0],"
         " texture: {image: '" +
         path + "'}}\ntrajectory: {pose: {position: [0, 0, 1]}}\n";
}

std::string tempTexture(const std::string& suffix) {
  return "/tmp/hdr_stereo_texture_" + std::to_string(::getpid()) + suffix;
}

void writeBytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

// An image texture is charged with its real size: the estimate of a 64 x 48
// PNG face is that of 64 x 48 texels, and the face is built at that size.
TEST(SceneMemory, ImageTexturesAreChargedWithTheirHeadersSize) {
  const std::string path = tempTexture(".png");
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(48, 64, CV_8U, cv::Scalar(128)), png));
  writeBytes(path, png);
  const Scene scene = parseScene(imageScene(path), "image.yaml");
  ASSERT_EQ(scene.quads.size(), 1u);
  EXPECT_EQ(scene.quads[0].texture.image_size, cv::Size(64, 48));
  EXPECT_LT(estimateSceneMemoryBytes(scene), std::size_t{4096} * 4096 * 4);
  EXPECT_EQ(makeAlbedoTexture(scene.quads[0]).size(), cv::Size(64, 48));
  std::remove(path.c_str());
}

// A small PNG whose header says 30000 x 30000 passed the budget (which
// assumed 4096 x 4096) and failed deep in OpenCV; now refused at parse time
// from its header, naming the file, the size and the budget.
TEST(SceneMemory, AnImageThatDecodesBeyondTheBudgetIsRefusedFromItsHeader) {
  const std::string path = tempTexture("_huge.png");
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(8, 8, CV_8U, cv::Scalar(0)), png));
  for (int i = 0; i < 2; ++i) {  // IHDR width and height: 30000, big-endian
    png[16 + 4 * i + 2] = 30000 >> 8;
    png[16 + 4 * i + 3] = 30000 & 0xff;
  }
  writeBytes(path, png);
  const std::string error = errorOf(imageScene(path));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("30000 x 30000"), std::string::npos) << error;
  EXPECT_NE(error.find("budget"), std::string::npos) << error;
  std::remove(path.c_str());
}

// A texture that is a FIFO hung camera_node in open(); a folder or a
// device, or a file that is not PNG or JPEG, is refused by name as well.
TEST(SceneFile, TexturesThatAreNotRegularImageFilesAreRefusedByName) {
  const std::string fifo = tempTexture("_fifo.png");
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  std::string error = errorOf(imageScene(fifo));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_NE(error.find(fifo), std::string::npos) << error;
  EXPECT_NE(error.find("a FIFO, not a regular file"), std::string::npos) << error;
  std::remove(fifo.c_str());
  error = errorOf(imageScene("/tmp"));
  EXPECT_NE(error.find("a folder"), std::string::npos) << error;
  error = errorOf(imageScene("/dev/zero"));
  EXPECT_NE(error.find("a character device"), std::string::npos) << error;
  const std::string text = tempTexture(".txt");
  std::ofstream(text) << "not an image\n";
  error = errorOf(imageScene(text));
  EXPECT_NE(error.find("not a PNG or JPEG"), std::string::npos) << error;
  std::remove(text.c_str());
}

// A scene file that is a FIFO, a device or a folder is refused at once by name.
TEST(SceneFile, SceneFilesThatAreNotRegularFilesAreRefusedByName) {
  const std::string fifo = tempTexture("_scene.yaml");
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& [path, kind] : {std::pair<std::string, std::string>{fifo, "a FIFO"},
                                   {"/dev/zero", "a character device"},
                                   {"/tmp", "a folder"}}) {
    try {
      loadSceneFile(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const SceneError& error) {
      EXPECT_NE(std::string(error.what()).find("scene file '" + path + "': it is " + kind),
                std::string::npos)
          << error.what();
    }
  }
  std::remove(fifo.c_str());
}

// Deep nesting gave yaml-cpp's "bad file" (and recursion without a bound
// in yaml-cpp 0.6, Noetic's): refused naming the line and what is wrong.
TEST(SceneFile, DeepNestingIsRefusedSayingSo) {
  const std::string deep = "objects: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  const std::string error = errorOf(deep);
  EXPECT_EQ(error,
            "bad.yaml:1: [ ] or { } nested more than 64 deep (a scene file is a few levels deep)");
  EXPECT_EQ(error.find("bad file"), std::string::npos);
}

TEST(SceneMemory, ShippedScenesFitTheBudget) {
  for (const char* name : {"corner_lamp", "shed_drive", "shadow_obstacle", "loading_dock",
                           "indoor_outdoor_indoor", "industrial_street", "underpass"}) {
    const Scene scene = loadSceneFile(shippedScenesDirectory() + "/" + name + ".yaml");
    const std::size_t bytes = estimateSceneMemoryBytes(scene);
    std::printf("%s: estimated %zu MiB\n", name, bytes >> 20);
    EXPECT_LT(bytes, kSceneMemoryBudgetBytes) << name;
    EXPECT_GT(bytes, 0u) << name;
  }
}

TEST(SceneFile, LampScheduleIsRead) {
  const Scene scene = parseScene(std::string(kMinimal) +
                                     "lights:\n"
                                     "  - {type: lamp, name: l, position: [0, 0, 2], "
                                     "intensity_cd: 100, schedule: [[10, 20], [30, 31]]}\n",
                                 "lamp.yaml");
  ASSERT_EQ(scene.findLamp("l"), 0);
  const Light& lamp = scene.lights[0];
  EXPECT_FALSE(lamp.isOnAt(9.99));
  EXPECT_TRUE(lamp.isOnAt(10.0));
  EXPECT_TRUE(lamp.isOnAt(19.99));
  EXPECT_FALSE(lamp.isOnAt(20.0));
  EXPECT_TRUE(lamp.isOnAt(30.5));
  EXPECT_EQ(scene.findLamp("other"), -1);
}

TEST(LampSchedule, ParsesTextForms) {
  const auto twice = parseLampSchedule("10:20,30.5:35");
  ASSERT_EQ(twice.size(), 2u);
  EXPECT_DOUBLE_EQ(twice[0].on_s, 10.0);
  EXPECT_DOUBLE_EQ(twice[0].off_s, 20.0);
  EXPECT_DOUBLE_EQ(twice[1].on_s, 30.5);
  EXPECT_TRUE(parseLampSchedule("on").empty());
  EXPECT_TRUE(parseLampSchedule("").empty());
  Light lamp;
  lamp.schedule = parseLampSchedule("off");
  EXPECT_FALSE(lamp.isOnAt(0.0));
  EXPECT_FALSE(lamp.isOnAt(100.0));
  EXPECT_THROW(parseLampSchedule("10-20"), SceneError);
  EXPECT_THROW(parseLampSchedule("20:10"), SceneError);
  EXPECT_THROW(parseLampSchedule("10:20x"), SceneError);
}

}  // namespace
}  // namespace hdr_stereo::sim
