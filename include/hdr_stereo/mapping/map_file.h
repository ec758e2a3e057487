#pragma once

#include <octomap/OcTree.h>

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>

namespace hdr_stereo::mapping {

class MapFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MapFormat {
  kBinary,  // .bt: occupancy only (leaves become clamped free/occupied)
  kFull,    // .ot: full octree with log-odds
};

// The format that `path`'s extension names; throws MapFileError otherwise.
MapFormat mapFormatOf(const std::string& path);

// Writes `tree` to `path`; the extension selects the format (.bt or .ot). A
// .bt is written at maximum likelihood and pruned, as OctoMap's writeBinary
// and octomap_server's saves write it (a copy of the tree is made for this:
// the map's memory twice during the save); .ot keeps the log-odds and the
// tree's nodes as they are. The tree itself is not changed. The write is atomic
// (hdr_stereo::writeFileAtomically): a kill or a full disk during the save leaves the previous file
// at `path` whole. Throws MapFileError for another extension or any failed write (including a full
// disk), naming the path and the failed call.
void saveMap(const octomap::OcTree& tree, const std::string& path);

// The largest map file loadMap reads [bytes]: 1 GiB. The bytes, the checked
// copy OctoMap reads and the tree are in memory at once while it loads.
constexpr std::size_t kMaxMapFileBytes = std::size_t{1} << 30;

// Reads a .bt or .ot file written by saveMap (or octomap_server). Only a
// regular file of at most kMaxMapFileBytes is read (a FIFO, a device or a
// folder is refused by name, and the open never blocks). The file is
// checked completely before OctoMap sees it (header, resolution within
// OccupancyParams' range, node structure within the tree depth, node count
// against the header, exact length, finite log-odds), so a truncated, garbage
// or absurd file is refused. Throws MapFileError naming the path and what is
// wrong.
std::unique_ptr<octomap::OcTree> loadMap(const std::string& path);

// loadMap on the bytes of a file; `name` is only for messages.
std::unique_ptr<octomap::OcTree> parseMap(const std::string& bytes, MapFormat format,
                                          const std::string& name);

}  // namespace hdr_stereo::mapping
