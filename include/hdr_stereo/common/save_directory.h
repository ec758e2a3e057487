#pragma once

// Where a save requested from outside (a ROS service call: any client on the
// ROS graph) may write: inside one folder the node's user chose, never
// through a link to a place outside it, never creating a dangling link's
// target. The contents check (only a map replaces a map) is the writer's
// (mapping::saveMap).

#include <stdexcept>
#include <string>

namespace hdr_stereo {

class SavePathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The real path (realpath) of the folder saves go to; the folder is made
// (with its missing parents, 0775, as mkdir -p) when it is missing. Throws
// SavePathError "<label> '<directory>': <why>" when it cannot be made or
// resolved, or is not a folder.
std::string prepareSaveDirectory(const std::string& directory, const std::string& label);

// True when the real path `path` is `directory` (a real path) or below it.
bool isWithinDirectory(const std::string& path, const std::string& directory);

// The file a save to `path` writes: `path` with its folder resolved. Refused
// (SavePathError naming `path`, and `label` with `real_directory` when it is
// outside) unless `path` is absolute, its folder resolves into
// `real_directory` (prepareSaveDirectory's result) or below, and, when `path`
// is a symbolic link, the link resolves to an existing file there too (a
// dangling link is refused: its target is never created).
std::string resolveSavePath(const std::string& path, const std::string& real_directory,
                            const std::string& label);

}  // namespace hdr_stereo
