#include "hdr_stereo/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace hdr_stereo {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw AtomicFileError("cannot write '" + path + "': " + what + ": " + std::strerror(error));
}

// The file that will be replaced: `path`, or the existing file its symlink
// chain points to. A dangling link is refused: writing would create its
// target, a file the caller never named.
std::string resolvedTarget(const std::string& path) {
  struct stat link_info;
  if (::lstat(path.c_str(), &link_info) != 0 || !S_ISLNK(link_info.st_mode)) return path;
  char resolved[PATH_MAX];
  if (::realpath(path.c_str(), resolved) != nullptr) return resolved;
  const int error = errno;
  std::vector<char> target(PATH_MAX + 1, '\0');
  const ssize_t n = ::readlink(path.c_str(), target.data(), PATH_MAX);
  throw AtomicFileError("cannot write '" + path + "': it is a symbolic link to '" +
                        (n > 0 ? std::string(target.data(), static_cast<std::size_t>(n)) : "?") +
                        "', which cannot be resolved (" + std::strerror(error) +
                        "); a link's target is never created");
}

std::string folderOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string atomicWriteTarget(const std::string& path) {
  return resolvedTarget(path);
}

std::string atomicTemporaryPrefix(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  // "." + name + ".tmp." + 6 random characters within NAME_MAX (255): a
  // legal name of up to 255 characters has a legal temporary name.
  constexpr std::size_t kKept = NAME_MAX - 1 - 5 - 6;
  return "." + name.substr(0, kKept) + ".tmp.";
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  if (path.empty()) throw AtomicFileError("cannot write a file with an empty path");
  const std::string target = resolvedTarget(path);
  struct stat info;
  if (::stat(target.c_str(), &info) == 0 && !S_ISREG(info.st_mode)) {
    throw AtomicFileError("cannot write '" + path + "': it exists and is not a regular file" +
                          (target != path ? " (it points to '" + target + "')" : ""));
  }
  const std::string folder = folderOf(target);
  std::string temporary = folder + "/" + atomicTemporaryPrefix(target) + "XXXXXX";
  std::vector<char> name(temporary.begin(), temporary.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) fail(path, "cannot create a temporary file in '" + folder + "'", errno);
  temporary = name.data();
  auto abandon = [&](const std::string& what, int error) {
    ::close(fd);
    ::unlink(temporary.c_str());
    fail(path, what, error);
  };
  // Keep the permissions of the file being replaced (mkstemp makes 0600).
  const mode_t mode = ::stat(target.c_str(), &info) == 0 ? (info.st_mode & 07777) : 0644;
  if (::fchmod(fd, mode) != 0) abandon("fchmod", errno);
  const char* data = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      abandon("write", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  if (::fsync(fd) != 0) abandon("fsync", errno);
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(path, "close", error);
  }
  if (::rename(temporary.c_str(), target.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(path, "rename of '" + temporary + "'", error);
  }
  // The rename itself is durable only once the folder is synced.
  const int folder_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
  if (folder_fd >= 0) {
    ::fsync(folder_fd);
    ::close(folder_fd);
  }
}

}  // namespace hdr_stereo
