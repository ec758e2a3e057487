#pragma once

// Scene files: YAML read at run time, so new scenes need no rebuild. The
// format is described in doc/simulator.md. Errors name the file and line.

#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/sim/scene.h"

namespace hdr_stereo::sim {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses a scene file; throws SceneError ("<file>:<line>: <what>") on a missing
// file, bad YAML, an unknown key, a missing key or a value out of range.
Scene loadSceneFile(const std::string& path);

// The same from YAML text; `source_name` stands for the file in messages and
// relative image paths are resolved against `base_dir`.
Scene parseScene(const std::string& yaml_text, const std::string& source_name,
                 const std::string& base_dir = ".");

// A lamp schedule from text, e.g. a ROS parameter: "10:20" (on at 10 s, off
// at 20 s), "10:20,30:35" (twice), "off" (never on), "" or "on" (always on).
// Throws SceneError naming the bad part.
std::vector<LampInterval> parseLampSchedule(const std::string& text);

// The shipped scenes' directory: share/hdr_stereo/scenes of the install space
// the library was loaded from, else the source tree's scenes/ (a build or
// devel space).
std::string shippedScenesDirectory();

// A shipped scene's name ("shed_drive") or a file path (anything with a '/' or
// ending in .yaml) -> the file to load.
std::string resolveScenePath(const std::string& name_or_path);

}  // namespace hdr_stereo::sim
