#pragma once

// Reading a file a user names (a map, a scene, a texture) without trusting
// what is at the path: a FIFO would block open() (deaf to SIGINT), a device
// would be read for gigabytes, a folder gives a misleading error. Only a
// regular file of at most a given size is read.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace hdr_stereo {

class FileReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the file type in `mode` (struct stat's st_mode) is, in words: "a
// regular file", "a FIFO", "a folder", "a character device", ...
std::string fileTypeName(unsigned mode);

// The bytes of the regular file at `path` (symlinks followed), at most
// `max_bytes` of them. The file is opened with O_NONBLOCK (a FIFO cannot block
// the open) and checked with fstat on the open descriptor: anything but a
// regular file, or one larger than `max_bytes`, is refused before a byte is
// read; a file that grows while it is read is refused at `max_bytes` + 1.
// Throws FileReadError "<what> '<path>': <why>", e.g. "map file '/tmp/m.bt':
// it is a FIFO, not a regular file".
std::string readRegularFile(const std::string& path, std::size_t max_bytes,
                            const std::string& what);

}  // namespace hdr_stereo
