#pragma once

#include <octomap/OcTree.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace hdr_stereo::mapping {

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `tree` to `path`; the extension selects the format: .bt (binary,
// occupancy only: leaves become clamped free/occupied) or .ot (full octree with
// log-odds). The tree itself is not changed. Throws MapFileError for another
// extension or a failed write, naming the path.
void saveMap(const octomap::OcTree& tree, const std::string& path);

// Reads a .bt or .ot file written by saveMap (or octomap_server). Throws
// MapFileError when the file is missing, unreadable or not an OcTree.
std::unique_ptr<octomap::OcTree> loadMap(const std::string& path);

}  // namespace hdr_stereo::mapping
