#include "hdr_stereo/common/regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace hdr_stereo {

std::string fileTypeName(unsigned mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

std::string readRegularFile(const std::string& path, std::size_t max_bytes,
                            const std::string& what) {
  const auto fail = [&](const std::string& why) -> FileReadError {
    return FileReadError(what + " '" + path + "': " + why);
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) throw fail(std::string("cannot open it: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info;
  if (::fstat(fd, &info) != 0) throw fail(std::string("fstat: ") + std::strerror(errno));
  if (!S_ISREG(info.st_mode)) {
    throw fail("it is " + fileTypeName(info.st_mode) + ", not a regular file");
  }
  if (static_cast<unsigned long long>(info.st_size) > max_bytes) {
    throw fail("it has " + std::to_string(info.st_size) + " bytes, more than the " +
               std::to_string(max_bytes) + " a " + what + " may have");
  }
  std::string bytes(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t used = 0;
  for (;;) {
    if (used == bytes.size()) {
      if (bytes.size() > max_bytes) {
        throw fail("it grew beyond the " + std::to_string(max_bytes) + " bytes a " + what +
                   " may have while it was read");
      }
      // Room to see whether the file grew since fstat (never beyond max + 1).
      bytes.resize(std::min(max_bytes + 1, bytes.size() + 65536));
    }
    const ssize_t n = ::read(fd, &bytes[used], bytes.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw fail(std::string("read: ") + std::strerror(errno));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
  }
  bytes.resize(used);
  if (used > max_bytes) {
    throw fail("it grew beyond the " + std::to_string(max_bytes) + " bytes a " + what +
               " may have while it was read");
  }
  return bytes;
}

}  // namespace hdr_stereo
