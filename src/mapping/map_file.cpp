#include "hdr_stereo/mapping/map_file.h"

#include <fcntl.h>
#include <octomap/AbstractOcTree.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

#include "hdr_stereo/common/atomic_file.h"
#include "hdr_stereo/common/regular_file.h"
#include "hdr_stereo/mapping/mapper_params.h"

namespace hdr_stereo::mapping {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

const char* kFullHeader = "# Octomap OcTree file";           // AbstractOcTree::fileHeader
const char* kBinaryHeader = "# Octomap OcTree binary file";  // AbstractOccupancyOcTree's
constexpr unsigned kTreeDepth = 16;                          // OcTree's key depth
constexpr std::size_t kFullNodeBytes = sizeof(float) + 1;    // log-odds + child bits

struct Header {
  std::string id;
  unsigned long long size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;  // first byte after the "data" line
};

// OctoMap's text header (AbstractOcTree::readHeader's keywords), parsed
// strictly: a bad number or a missing keyword is an error, not a default.
Header readHeader(const std::string& bytes, const char* first_line, const std::string& name) {
  auto fail = [&](const std::string& what) {
    throw MapFileError("'" + name + "' is not a valid OctoMap file: " + what);
  };
  std::size_t pos = 0;
  auto nextLine = [&](std::string& line) {
    if (pos >= bytes.size()) return false;
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) fail("the header ends before its 'data' line");
    line = bytes.substr(pos, end - pos);
    pos = end + 1;
    return true;
  };
  std::string line;
  if (!nextLine(line) || line.compare(0, std::strlen(first_line), first_line) != 0) {
    fail(std::string("the first line is not '") + first_line + "'");
  }
  Header header;
  bool has_size = false;
  while (true) {
    if (!nextLine(line)) fail("the header ends before its 'data' line");
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "data") break;
    if (keyword == "id") {
      words >> header.id;
    } else if (keyword == "size") {
      std::string value;
      words >> value;
      char* end = nullptr;
      header.size = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0') fail("bad size '" + value + "'");
      has_size = true;
    } else if (keyword == "res") {
      std::string value;
      words >> value;
      char* end = nullptr;
      header.resolution = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0' || !std::isfinite(header.resolution) ||
          !(header.resolution > 0.0)) {
        fail("bad resolution '" + value + "'");
      }
    }  // other keywords: skipped, as OctoMap does
  }
  if (header.id != "OcTree") fail("it holds '" + header.id + "', not an OcTree");
  if (!has_size) fail("the header has no size");
  if (!(header.resolution > 0.0)) fail("the header has no resolution");
  // The range a map's resolution may have (OccupancyParams::validate's):
  // a legal but absurd one (1e-5, 1e300) would load and map nothing.
  OccupancyParams resolution_only;
  resolution_only.resolution = header.resolution;
  const std::string range_error = resolution_only.validate();
  if (!range_error.empty()) fail("its header's " + range_error + " m");
  header.data_offset = pos;
  return header;
}

// Walks the node data as OctoMap's reader will, without recursion and
// without trusting a byte: returns the node count, or throws.
std::size_t checkNodes(const std::string& bytes, std::size_t offset, MapFormat format,
                       const std::string& name) {
  auto fail = [&](const std::string& what) {
    throw MapFileError("'" + name + "' is corrupt or truncated: " + what);
  };
  // Each entry: how many children of a node at this depth are still to be read.
  std::vector<unsigned> pending_children;
  std::size_t nodes = 0;
  std::size_t pos = offset;
  if (format == MapFormat::kFull) {
    // Pre-order: log-odds (float), a byte with one bit per existing child, the children.
    unsigned depth = 0;
    do {
      if (bytes.size() - pos < kFullNodeBytes) {
        fail("node " + std::to_string(nodes) + " lies beyond the end of the file");
      }
      float log_odds;
      std::memcpy(&log_odds, bytes.data() + pos, sizeof(log_odds));
      const unsigned char children = static_cast<unsigned char>(bytes[pos + sizeof(float)]);
      pos += kFullNodeBytes;
      ++nodes;
      if (!std::isfinite(log_odds))
        fail("node " + std::to_string(nodes - 1) + " has log-odds NaN or inf");
      depth = static_cast<unsigned>(pending_children.size());
      const unsigned count = static_cast<unsigned>(__builtin_popcount(children));
      if (count > 0 && depth >= kTreeDepth) fail("a node lies deeper than the tree depth 16");
      if (count > 0) {
        pending_children.push_back(count);
      } else {
        // A leaf: close every level whose children are all read.
        while (!pending_children.empty() && --pending_children.back() == 0) {
          pending_children.pop_back();
        }
      }
    } while (!pending_children.empty());
  } else {
    // Per inner node two bytes, two bits per child: 01 occupied leaf, 10 free
    // leaf, 11 inner (its own two bytes follow, depth first), 00 none.
    // pending_children holds the inner children still to be read per level.
    do {
      if (bytes.size() - pos < 2) {
        fail("node " + std::to_string(nodes) + " lies beyond the end of the file");
      }
      const unsigned bits = static_cast<unsigned char>(bytes[pos]) |
                            static_cast<unsigned>(static_cast<unsigned char>(bytes[pos + 1])) << 8;
      pos += 2;
      ++nodes;
      unsigned inner = 0;
      for (unsigned child = 0; child < 8; ++child) {
        const unsigned state = (bits >> (2 * child)) & 3u;
        if (state == 3u) {
          ++inner;
        } else if (state != 0u) {
          ++nodes;  // a leaf child
        }
      }
      const unsigned depth = static_cast<unsigned>(pending_children.size());
      if (bits != 0 && depth + 1 > kTreeDepth) fail("a node lies deeper than the tree depth 16");
      // OctoMap marks a child inner (11) only when it has children itself.
      if (bits == 0 && depth > 0) fail("a node marked inner has no children");
      if (inner > 0) {
        pending_children.push_back(inner);
      } else {
        while (!pending_children.empty() && --pending_children.back() == 0) {
          pending_children.pop_back();
        }
      }
    } while (!pending_children.empty());
  }
  if (pos != bytes.size()) {
    fail(std::to_string(bytes.size() - pos) + " bytes follow the last node");
  }
  return nodes;
}

// Refuses a save that would replace a file that is not a map of `format`:
// through a link to a file of another name, or over an existing file that
// does not start with an OctoMap header (an empty file is no loss).
void checkReplacesOnlyAMap(const std::string& path, MapFormat format) {
  const std::string target = atomicWriteTarget(path);
  const auto fail = [&](const std::string& why) {
    return MapFileError("cannot write '" + path + "': " + why + "; a save replaces only a map");
  };
  const char* extension = format == MapFormat::kBinary ? ".bt" : ".ot";
  if (target != path && !endsWith(target, extension)) {
    throw fail("it is a symbolic link to '" + target + "', not a " + extension + " file");
  }
  const int fd = ::open(target.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    if (errno == ENOENT) return;  // nothing there yet
    // There, but what it holds cannot be seen: it may not be a map.
    throw fail("'" + target +
               "' cannot be read to check that it is a map: " + std::strerror(errno));
  }
  struct stat info;
  char head[32] = {};
  ssize_t n = -1;
  const bool regular = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
  if (regular) n = ::read(fd, head, sizeof(head));
  const int read_error = errno;
  ::close(fd);
  if (!regular || n == 0) return;  // not regular: writeFileAtomically refuses it by type
  if (n < 0) {
    throw fail("'" + target +
               "' cannot be read to check that it is a map: " + std::strerror(read_error));
  }
  const std::string shown = target != path ? "'" + target + "' (where it links)" : "it";
  const char* magic = "# Octomap OcTree";
  if (n < static_cast<ssize_t>(std::strlen(magic)) ||
      std::memcmp(head, magic, std::strlen(magic)) != 0) {
    throw fail(shown + " exists and is not an OctoMap file");
  }
}

}  // namespace

MapFormat mapFormatOf(const std::string& path) {
  if (endsWith(path, ".bt")) return MapFormat::kBinary;
  if (endsWith(path, ".ot")) return MapFormat::kFull;
  throw MapFileError("map file '" + path + "' must end in .bt or .ot");
}

void saveMap(const octomap::OcTree& tree, const std::string& path) {
  const MapFormat format = mapFormatOf(path);
  std::ostringstream buffer(std::ios::out | std::ios::binary);
  bool ok = false;
  if (format == MapFormat::kBinary) {
    // .bt holds one bit of occupancy per node: written as octomap's own
    // writeBinary writes it (max likelihood, then pruned, so that eight
    // children of one state are one node, as convert_octree would leave it),
    // but on a copy: writeBinary would collapse the live map's log-odds.
    octomap::OcTree binary(tree);
    binary.toMaxLikelihood();
    binary.prune();
    ok = binary.writeBinaryConst(buffer);
  } else {
    ok = tree.write(buffer);
  }
  if (!ok || !buffer) throw MapFileError("could not serialize the map for '" + path + "'");
  try {
    checkReplacesOnlyAMap(path, format);
    writeFileAtomically(path, buffer.str());
  } catch (const AtomicFileError& error) {
    throw MapFileError(error.what());
  }
}

std::unique_ptr<octomap::OcTree> parseMap(const std::string& bytes, MapFormat format,
                                          const std::string& name) {
  const Header header =
      readHeader(bytes, format == MapFormat::kBinary ? kBinaryHeader : kFullHeader, name);
  std::size_t nodes = 0;
  if (header.data_offset < bytes.size()) {
    nodes = checkNodes(bytes, header.data_offset, format, name);
  }
  if (nodes != header.size) {
    throw MapFileError("'" + name + "' is corrupt or truncated: its header says " +
                       std::to_string(header.size) + " nodes, its data holds " +
                       std::to_string(nodes));
  }
  // OctoMap reads exactly what was checked: a canonical header, then the data.
  std::ostringstream canonical(std::ios::out | std::ios::binary);
  canonical.precision(17);
  canonical << (format == MapFormat::kBinary ? kBinaryHeader : kFullHeader) << "\nid OcTree\nsize "
            << header.size << "\nres " << header.resolution << "\ndata\n";
  canonical.write(bytes.data() + header.data_offset,
                  static_cast<std::streamsize>(bytes.size() - header.data_offset));
  std::istringstream in(canonical.str(), std::ios::in | std::ios::binary);
  if (format == MapFormat::kBinary) {
    auto tree = std::make_unique<octomap::OcTree>(header.resolution);
    if (!tree->readBinary(in)) throw MapFileError("'" + name + "' is not a binary OcTree");
    return tree;
  }
  std::unique_ptr<octomap::AbstractOcTree> read(octomap::AbstractOcTree::read(in));
  auto* tree = dynamic_cast<octomap::OcTree*>(read.get());
  if (tree == nullptr) throw MapFileError("'" + name + "' does not hold an OcTree");
  read.release();
  return std::unique_ptr<octomap::OcTree>(tree);
}

std::unique_ptr<octomap::OcTree> loadMap(const std::string& path) {
  const MapFormat format = mapFormatOf(path);
  std::string bytes;
  try {
    bytes = readRegularFile(path, kMaxMapFileBytes, "map file");
  } catch (const FileReadError& error) {
    throw MapFileError(error.what());
  }
  return parseMap(bytes, format, path);
}

}  // namespace hdr_stereo::mapping
