#include "hdr_stereo/sim/scene_file.h"

#include <yaml-cpp/yaml.h>

#include "hdr_stereo/common/parameter_range.h"
#include "hdr_stereo/common/regular_file.h"
#include "hdr_stereo/sim/scene_memory.h"
#include "hdr_stereo/sim/surface_texture.h"

#include <dlfcn.h>
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

namespace hdr_stereo::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr std::size_t kMaxFaces = 32767;  // int16 face ids
// A scene is a description, not data: the largest shipped one is ~4 KB. The
// bound is checked before YAML parsing, which costs ~100x the text in memory.
constexpr std::size_t kMaxSceneFileBytes = std::size_t{1} << 20;

// Reads YAML nodes, turning every problem into "<file>:<line>: <what>".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    std::ostringstream message;
    message << source_;
    if (node.IsDefined() && node.Mark().line >= 0) message << ":" << node.Mark().line + 1;
    message << ": " << what;
    throw SceneError(message.str());
  }

  // Rejects a key given twice (YAML would keep one silently).
  void checkUnique(const YAML::Node& map, const std::string& context) const {
    std::set<std::string> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!seen.insert(key).second) fail(entry.first, "duplicate key '" + key + "' in " + context);
    }
  }

  // Rejects keys outside `allowed`, so that typos do not pass silently, and
  // duplicate keys.
  void checkKeys(const YAML::Node& map, const std::string& context,
                 const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, context + " must be a map");
    checkUnique(map, context);
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
        fail(entry.first, "unknown key '" + key + "' in " + context + " (allowed: " + list + ")");
      }
    }
  }

  const YAML::Node required(const YAML::Node& map, const std::string& key,
                            const std::string& context) const {
    const YAML::Node value = map[key];
    if (!value) fail(map, context + " needs key '" + key + "'");
    return value;
  }

  double number(const YAML::Node& node, const std::string& key, double min, double max) const {
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, "'" + key + "' must be a number");
    }
    const std::string outside = common::outsideRange(("'" + key + "'").c_str(), value, min, max);
    if (!outside.empty()) fail(node, outside);
    return value;
  }

  double number(const YAML::Node& map, const std::string& key, double fallback, double min,
                double max) const {
    const YAML::Node value = map[key];
    return value ? number(value, key, min, max) : fallback;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, "'" + key + "' must be [x, y, z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(node[i], key, -1e6, 1e6);
    return v;
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, "'" + key + "' must be a string");
    return node.as<std::string>();
  }

  bool flag(const YAML::Node& map, const std::string& key, bool fallback) const {
    const YAML::Node value = map[key];
    if (!value) return fallback;
    try {
      return value.as<bool>();
    } catch (const YAML::Exception&) {
      fail(value, "'" + key + "' must be true or false");
    }
  }

 private:
  std::string source_;
};

class SceneParser {
 public:
  SceneParser(const std::string& source, std::string base_dir)
      : reader_(source), base_dir_(std::move(base_dir)) {}

  Scene parse(const YAML::Node& root) {
    const Reader& r = reader_;
    if (!root.IsMap()) r.fail(root, "a scene file must be a map");
    r.checkKeys(root, "the scene",
                {"name", "frame_rate_hz", "background_cd_m2", "lightmap_texel_m", "max_range_m",
                 "materials", "objects", "lights", "trajectory"});
    Scene scene;
    if (root["name"]) scene.name = r.text(root["name"], "name");
    scene.frame_rate_hz = r.number(root, "frame_rate_hz", 25.0, 0.1, 1000.0);
    scene.background_cd_m2 = r.number(root, "background_cd_m2", 0.0, 0.0, 1e9);
    scene.lightmap_texel_m = r.number(root, "lightmap_texel_m", 0.05, 0.001, 10.0);
    scene.max_range_m = r.number(root, "max_range_m", 0.0, 0.0, 1e6);
    if (const YAML::Node materials = root["materials"]) {
      if (!materials.IsMap()) r.fail(materials, "'materials' must be a map of name: texture");
      r.checkUnique(materials, "'materials'");
      for (const auto& entry : materials) {
        materials_[entry.first.as<std::string>()] = texture(entry.second);
      }
    }
    const YAML::Node objects = r.required(root, "objects", "the scene");
    if (!objects.IsSequence()) r.fail(objects, "'objects' must be a list");
    // Before any object is read: every object makes at least one face.
    if (objects.size() > kMaxFaces) {
      r.fail(objects, std::to_string(objects.size()) + " objects, more than " +
                          std::to_string(kMaxFaces) + " faces");
    }
    for (const auto& object : objects) parseObject(object, &scene);
    if (scene.quads.size() > kMaxFaces) {
      r.fail(objects, "more than " + std::to_string(kMaxFaces) + " faces");
    }
    if (const YAML::Node lights = root["lights"]) {
      if (!lights.IsSequence()) r.fail(lights, "'lights' must be a list");
      for (const auto& light : lights) scene.lights.push_back(parseLight(light));
    }
    scene.trajectory = parseTrajectory(r.required(root, "trajectory", "the scene"));
    return scene;
  }

 private:
  TextureSpec texture(const YAML::Node& node) const {
    const Reader& r = reader_;
    if (node.IsScalar()) {
      const auto it = materials_.find(node.as<std::string>());
      if (it == materials_.end()) r.fail(node, "unknown material '" + node.as<std::string>() + "'");
      return it->second;
    }
    r.checkKeys(node, "a texture",
                {"albedo", "contrast", "realistic_contrast", "scale_m", "image", "albedo_min",
                 "albedo_max", "specular", "shininess"});
    TextureSpec spec;
    spec.albedo = r.number(node, "albedo", spec.albedo, 0.0, 1.0);
    spec.contrast = r.number(node, "contrast", spec.contrast, 0.0, 0.95);
    if (node["realistic_contrast"]) {
      spec.realistic_contrast = r.number(node, "realistic_contrast", 0.0, 0.0, 0.95);
    }
    spec.scale_m = r.number(node, "scale_m", spec.scale_m, 1e-3, 100.0);
    if (const YAML::Node image = node["image"]) {
      spec.kind = TextureSpec::Kind::kImage;
      spec.image_path = r.text(image, "image");
      if (!spec.image_path.empty() && spec.image_path[0] != '/') {
        spec.image_path = base_dir_ + "/" + spec.image_path;
      }
      // Its header's size, so that the memory estimate charges the real one.
      try {
        spec.image_size = readTextureImage(spec.image_path).size;
      } catch (const SceneError& error) {
        r.fail(image, error.what());
      }
    }
    spec.albedo_min = r.number(node, "albedo_min", spec.albedo_min, 0.0, 1.0);
    spec.albedo_max = r.number(node, "albedo_max", spec.albedo_max, spec.albedo_min, 1.0);
    spec.specular = r.number(node, "specular", spec.specular, 0.0, 1.0);
    spec.shininess = r.number(node, "shininess", spec.shininess, 1.0, 10000.0);
    return spec;
  }

  // Fields every object has.
  Quad surface(const YAML::Node& node) {
    const Reader& r = reader_;
    Quad quad;
    if (node["name"]) quad.name = r.text(node["name"], "name");
    if (node["texture"]) quad.texture = texture(node["texture"]);
    quad.texel_m = r.number(node, "texel_m", 0.0, 0.0, 10.0);
    quad.emission_cd_m2 = r.number(node, "emission_cd_m2", 0.0, 0.0, 1e9);
    return quad;
  }

  void addQuad(Quad quad, Scene* scene) {
    quad.texture_seed = static_cast<uint32_t>(scene->quads.size() * 7919u + 17u);
    scene->quads.push_back(std::move(quad));
  }

  void parseObject(const YAML::Node& node, Scene* scene) {
    const Reader& r = reader_;
    if (!node.IsMap()) r.fail(node, "an object must be a map with a 'type'");
    const std::string type = r.text(r.required(node, "type", "an object"), "type");
    if (type == "rectangle") {
      r.checkKeys(node, "a rectangle",
                  {"type", "name", "texture", "texel_m", "emission_cd_m2", "origin", "u", "v",
                   "two_sided"});
      Quad quad = surface(node);
      quad.origin = r.vector3(r.required(node, "origin", "a rectangle"), "origin");
      quad.edge_u = r.vector3(r.required(node, "u", "a rectangle"), "u");
      quad.edge_v = r.vector3(r.required(node, "v", "a rectangle"), "v");
      if (quad.edge_u.cross(quad.edge_v).norm() < 1e-9) {
        r.fail(node, "rectangle edges u and v must not be parallel or zero");
      }
      const bool two_sided = r.flag(node, "two_sided", false);
      addQuad(quad, scene);
      if (two_sided) {
        quad.origin += quad.edge_u;
        quad.edge_u = -quad.edge_u;
        addQuad(quad, scene);
      }
    } else if (type == "box") {
      r.checkKeys(node, "a box",
                  {"type", "name", "texture", "texel_m", "emission_cd_m2", "center", "size",
                   "yaw_deg", "inside", "omit"});
      const Quad base = surface(node);
      const Eigen::Vector3d center = r.vector3(r.required(node, "center", "a box"), "center");
      const Eigen::Vector3d size = r.vector3(r.required(node, "size", "a box"), "size");
      if ((size.array() <= 0.0).any()) r.fail(node["size"], "box size must be positive");
      const double yaw = r.number(node, "yaw_deg", 0.0, -360.0, 360.0) * kDegToRad;
      const bool inside = r.flag(node, "inside", false);
      std::set<std::string> omit;
      if (const YAML::Node list = node["omit"]) {
        if (!list.IsSequence()) r.fail(list, "'omit' must be a list of face names");
        for (const auto& face : list) {
          const std::string name = r.text(face, "omit");
          if (!std::set<std::string>{"+x", "-x", "+y", "-y", "+z", "-z"}.count(name)) {
            r.fail(face, "box face '" + name + "' is not one of +x, -x, +y, -y, +z, -z");
          }
          omit.insert(name);
        }
      }
      const Eigen::Matrix3d rotation =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d half = size / 2.0;
      // Each face: outward axis, then two edge axes whose cross product is outward.
      const struct {
        const char* name;
        int axis;
        double sign;
        int a;
        int b;
      } faces[] = {{"+x", 0, 1, 1, 2},  {"-x", 0, -1, 2, 1}, {"+y", 1, 1, 2, 0},
                   {"-y", 1, -1, 0, 2}, {"+z", 2, 1, 0, 1},  {"-z", 2, -1, 1, 0}};
      for (const auto& face : faces) {
        if (omit.count(face.name)) continue;
        Eigen::Vector3d n = Eigen::Vector3d::Zero(), ea = Eigen::Vector3d::Zero(),
                        eb = Eigen::Vector3d::Zero();
        n[face.axis] = face.sign * half[face.axis];
        ea[face.a] = size[face.a];
        eb[face.b] = size[face.b];
        Quad quad = base;
        quad.name = base.name + face.name;
        Eigen::Vector3d origin = n - ea / 2.0 - eb / 2.0;
        if (inside) {  // a room: faces look inwards
          origin += ea;
          ea = -ea;
        }
        quad.origin = center + rotation * origin;
        quad.edge_u = rotation * ea;
        quad.edge_v = rotation * eb;
        addQuad(quad, scene);
      }
    } else {
      r.fail(node["type"], "unknown object type '" + type + "' (rectangle, box)");
    }
  }

  std::vector<LampInterval> schedule(const YAML::Node& node) const {
    const Reader& r = reader_;
    if (!node.IsSequence()) r.fail(node, "'schedule' must be a list of [on_s, off_s]");
    std::vector<LampInterval> intervals;
    for (const auto& item : node) {
      if (!item.IsSequence() || item.size() != 2) r.fail(item, "a schedule entry is [on_s, off_s]");
      LampInterval interval;
      interval.on_s = r.number(item[0], "on_s", -1e9, 1e9);
      interval.off_s = r.number(item[1], "off_s", interval.on_s, 1e9);
      intervals.push_back(interval);
    }
    return intervals;
  }

  Light parseLight(const YAML::Node& node) const {
    const Reader& r = reader_;
    if (!node.IsMap()) r.fail(node, "a light must be a map with a 'type'");
    const std::string type = r.text(r.required(node, "type", "a light"), "type");
    Light light;
    if (node["name"]) light.name = r.text(node["name"], "name");
    if (type == "sun") {
      r.checkKeys(node, "a sun",
                  {"type", "name", "azimuth_deg", "elevation_deg", "illuminance_lux"});
      light.kind = Light::Kind::kSun;
      const double azimuth = r.number(node, "azimuth_deg", 0.0, -360.0, 360.0) * kDegToRad;
      const double elevation =
          r.number(r.required(node, "elevation_deg", "a sun"), "elevation_deg", 0.5, 90.0) *
          kDegToRad;
      light.direction =
          Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      light.illuminance_lux =
          r.number(r.required(node, "illuminance_lux", "a sun"), "illuminance_lux", 0.0, 2e5);
    } else if (type == "sky") {
      r.checkKeys(
          node, "a sky",
          {"type", "name", "illuminance_lux", "zenith_cd_m2", "horizon_cd_m2", "directions"});
      light.kind = Light::Kind::kSky;
      light.illuminance_lux =
          r.number(r.required(node, "illuminance_lux", "a sky"), "illuminance_lux", 0.0, 2e5);
      light.zenith_cd_m2 = r.number(node, "zenith_cd_m2", light.illuminance_lux / M_PI, 0.0, 1e6);
      light.horizon_cd_m2 = r.number(node, "horizon_cd_m2", light.zenith_cd_m2, 0.0, 1e6);
      light.sky_directions = static_cast<int>(r.number(node, "directions", 24, 1, 256));
    } else if (type == "ambient") {
      r.checkKeys(node, "an ambient light",
                  {"type", "name", "illuminance_lux", "region", "bounce"});
      light.kind = Light::Kind::kAmbient;
      light.stands_in_for_bounce = r.flag(node, "bounce", false);
      light.illuminance_lux = r.number(r.required(node, "illuminance_lux", "an ambient light"),
                                       "illuminance_lux", 0.0, 2e5);
      if (const YAML::Node region = node["region"]) {
        r.checkKeys(region, "a region", {"min", "max"});
        light.has_region = true;
        light.region_min = r.vector3(r.required(region, "min", "a region"), "min");
        light.region_max = r.vector3(r.required(region, "max", "a region"), "max");
      }
    } else if (type == "lamp") {
      r.checkKeys(node, "a lamp",
                  {"type", "name", "position", "intensity_cd", "direction", "cone_deg",
                   "falloff_deg", "range_m", "schedule", "flicker_hz", "flicker_depth"});
      light.kind = Light::Kind::kLamp;
      light.position = r.vector3(r.required(node, "position", "a lamp"), "position");
      light.intensity_cd =
          r.number(r.required(node, "intensity_cd", "a lamp"), "intensity_cd", 0.0, 1e9);
      if (const YAML::Node direction = node["direction"]) {
        light.direction = r.vector3(direction, "direction");
        if (light.direction.norm() < 1e-9) r.fail(direction, "lamp direction must not be zero");
        light.direction.normalize();
      }
      light.cone_deg = r.number(node, "cone_deg", 180.0, 0.0, 180.0);
      light.falloff_deg = r.number(node, "falloff_deg", 0.0, 0.0, 180.0);
      light.range_m = r.number(node, "range_m", 0.0, 0.0, 1e6);
      if (node["schedule"]) light.schedule = schedule(node["schedule"]);
      light.flicker_hz = r.number(node, "flicker_hz", 0.0, 0.0, 1000.0);
      light.flicker_depth = r.number(node, "flicker_depth", 0.0, 0.0, 1.0);
    } else {
      r.fail(node["type"], "unknown light type '" + type + "' (sun, sky, ambient, lamp)");
    }
    return light;
  }

  Waypoint waypoint(const YAML::Node& node, bool* has_yaw) const {
    const Reader& r = reader_;
    r.checkKeys(node, "a pose", {"position", "yaw_deg", "pitch_deg", "roll_deg"});
    Waypoint w;
    w.position = r.vector3(r.required(node, "position", "a pose"), "position");
    *has_yaw = static_cast<bool>(node["yaw_deg"]);
    w.yaw_deg = r.number(node, "yaw_deg", 0.0, -720.0, 720.0);
    w.pitch_deg = r.number(node, "pitch_deg", 0.0, -90.0, 90.0);
    w.roll_deg = r.number(node, "roll_deg", 0.0, -180.0, 180.0);
    return w;
  }

  Trajectory parseTrajectory(const YAML::Node& node) const {
    const Reader& r = reader_;
    r.checkKeys(node, "the trajectory", {"pose", "waypoints", "speed_mps", "start_hold_s"});
    bool has_yaw = false;
    if (const YAML::Node pose = node["pose"]) {
      if (node["waypoints"]) r.fail(node, "a trajectory has either 'pose' or 'waypoints'");
      return Trajectory({waypoint(pose, &has_yaw)}, 0.0);
    }
    const YAML::Node list = r.required(node, "waypoints", "the trajectory");
    if (!list.IsSequence() || list.size() < 2) r.fail(list, "'waypoints' needs two or more poses");
    std::vector<Waypoint> waypoints;
    std::vector<bool> yaw_given;
    for (const auto& item : list) {
      waypoints.push_back(waypoint(item, &has_yaw));
      yaw_given.push_back(has_yaw);
    }
    // Without a yaw, a waypoint looks along the path (towards the next one).
    for (size_t i = 0; i < waypoints.size(); ++i) {
      if (yaw_given[i]) continue;
      const size_t j = i + 1 < waypoints.size() ? i : i - 1;
      const Eigen::Vector3d step = waypoints[j + 1].position - waypoints[j].position;
      waypoints[i].yaw_deg = std::atan2(step.y(), step.x()) / kDegToRad;
    }
    const double speed =
        r.number(r.required(node, "speed_mps", "the trajectory"), "speed_mps", 0.01, 100.0);
    const double hold = r.number(node, "start_hold_s", 0.0, 0.0, 1e6);
    return Trajectory(waypoints, speed, hold);
  }

  Reader reader_;
  std::string base_dir_;
  std::map<std::string, TextureSpec> materials_;
};

}  // namespace

bool Light::isOnAt(double time_s) const {
  if (schedule.empty()) return true;
  for (const auto& interval : schedule) {
    if (time_s >= interval.on_s && time_s < interval.off_s) return true;
  }
  return false;
}

int Scene::findLamp(const std::string& lamp_name) const {
  for (size_t i = 0; i < lights.size(); ++i) {
    if (lights[i].kind == Light::Kind::kLamp && lights[i].name == lamp_name) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

namespace {

// A scene nests a few levels deep; yaml-cpp recurses once per level (0.6,
// Noetic's, without a bound). Flow collections ([ ], { }) nested deeper than
// kMaxFlowNesting are refused before YAML sees them, naming the line.
constexpr int kMaxFlowNesting = 64;

void checkFlowNesting(const std::string& text, const std::string& source_name) {
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  for (const char c : text) {
    if (c == '\n') {
      ++line;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') {
      comment = true;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowNesting) {
        throw SceneError(source_name + ":" + std::to_string(line) + ": [ ] or { } nested more " +
                         "than " + std::to_string(kMaxFlowNesting) +
                         " deep (a scene file is a few levels deep)");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

Scene parseScene(const std::string& yaml_text, const std::string& source_name,
                 const std::string& base_dir) {
  if (yaml_text.size() > kMaxSceneFileBytes) {
    throw SceneError(source_name + ": " + std::to_string(yaml_text.size()) +
                     " bytes, more than the " + std::to_string(kMaxSceneFileBytes) +
                     " a scene file may have");
  }
  checkFlowNesting(yaml_text, source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& error) {
    // yaml-cpp 0.7's recursion guard says "bad file" (the message of a file
    // it cannot open): say what it means.
    const std::string what = error.msg == "bad file"
                                 ? "the YAML nests deeper than yaml-cpp parses (a scene file "
                                   "is a few levels deep)"
                                 : error.msg;
    throw SceneError(source_name + ":" + std::to_string(error.mark.line + 1) + ": " + what);
  }
  try {
    Scene scene = SceneParser(source_name, base_dir).parse(root);
    scene.source_path = source_name;
    checkSceneMemory(scene, source_name);
    return scene;
  } catch (const YAML::Exception& error) {
    throw SceneError(source_name + ":" + std::to_string(error.mark.line + 1) + ": " + error.msg);
  }
}

Scene loadSceneFile(const std::string& path) {
  // A regular file only (a FIFO would block the open, a device be read
  // for ever), of at most the size a scene may have.
  std::string text;
  try {
    text = readRegularFile(path, kMaxSceneFileBytes, "scene file");
  } catch (const FileReadError& error) {
    throw SceneError(error.what());
  }
  const size_t slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : path.substr(0, slash);
  Scene scene = parseScene(text, path, base_dir);
  if (scene.name.empty()) {
    const std::string file_name = slash == std::string::npos ? path : path.substr(slash + 1);
    scene.name = file_name.substr(0, file_name.find_last_of('.'));
  }
  return scene;
}

std::vector<LampInterval> parseLampSchedule(const std::string& text) {
  if (text.empty() || text == "on") return {};
  if (text == "off") return {LampInterval{0.0, 0.0}};
  std::vector<LampInterval> intervals;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const size_t colon = item.find(':');
    LampInterval interval;
    size_t used_on = 0, used_off = 0;
    try {
      if (colon == std::string::npos) throw std::invalid_argument("no colon");
      const std::string on = item.substr(0, colon), off = item.substr(colon + 1);
      interval.on_s = std::stod(on, &used_on);
      interval.off_s = std::stod(off, &used_off);
      if (used_on != on.size() || used_off != off.size()) throw std::invalid_argument("junk");
    } catch (const std::exception&) {
      throw SceneError("lamp schedule '" + text + "': '" + item +
                       "' is not on_s:off_s (e.g. 10:20)");
    }
    if (!(interval.off_s >= interval.on_s)) {
      throw SceneError("lamp schedule '" + text + "': '" + item + "' switches off before on");
    }
    intervals.push_back(interval);
  }
  return intervals;
}

namespace {

bool isDirectory(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

// The directory of the shared library holding this code (libhdr_stereo_core),
// empty if the loader does not say.
std::string libraryDirectory() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&shippedScenesDirectory), &info) == 0 || !info.dli_fname) {
    return "";
  }
  const std::string file = info.dli_fname;
  const auto slash = file.rfind('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}

}  // namespace

std::string shippedScenesDirectory() {
  // An install space (catkin_make install): <prefix>/lib/libhdr_stereo_core.so
  // beside <prefix>/share/hdr_stereo/scenes, wherever the prefix was moved.
  // A build or devel space has no such directory: the source tree's scenes.
  static const std::string directory = [] {
    const std::string lib = libraryDirectory();
    const std::string installed = lib + "/../share/hdr_stereo/scenes";
    return !lib.empty() && isDirectory(installed) ? installed : std::string(HDR_STEREO_SCENES_DIR);
  }();
  return directory;
}

std::string resolveScenePath(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos ||
      name_or_path.find(".yaml") != std::string::npos) {
    return name_or_path;
  }
  return shippedScenesDirectory() + "/" + name_or_path + ".yaml";
}

}  // namespace hdr_stereo::sim
