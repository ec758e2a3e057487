#include "hdr_stereo/mapping/map_file.h"

#include <octomap/AbstractOcTree.h>

#include <fstream>

namespace hdr_stereo::mapping {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

void saveMap(const octomap::OcTree& tree, const std::string& path) {
  bool ok = false;
  if (endsWith(path, ".bt")) {
    // writeBinaryConst: writeBinary would first collapse the live map to max likelihood.
    ok = tree.writeBinaryConst(path);
  } else if (endsWith(path, ".ot")) {
    ok = tree.write(path);
  } else {
    throw MapFileError("map file '" + path + "' must end in .bt or .ot");
  }
  if (!ok) throw MapFileError("could not write map file '" + path + "'");
}

std::unique_ptr<octomap::OcTree> loadMap(const std::string& path) {
  if (!std::ifstream(path).good()) throw MapFileError("cannot open map file '" + path + "'");
  if (endsWith(path, ".bt")) {
    auto tree = std::make_unique<octomap::OcTree>(0.1);  // resolution is read from the file
    if (!tree->readBinary(path)) throw MapFileError("'" + path + "' is not a binary OcTree");
    return tree;
  }
  if (endsWith(path, ".ot")) {
    std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(path));
    auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
    if (tree == nullptr) throw MapFileError("'" + path + "' does not hold an OcTree");
    read.release();
    return std::unique_ptr<octomap::OcTree>(tree);
  }
  throw MapFileError("map file '" + path + "' must end in .bt or .ot");
}

}  // namespace hdr_stereo::mapping
