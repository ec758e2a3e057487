#include "hdr_stereo/common/save_directory.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace hdr_stereo {

namespace {

// realpath as a string; false (errno set) when it cannot be resolved.
bool realPath(const std::string& path, std::string& resolved) {
  char buffer[PATH_MAX];
  if (::realpath(path.c_str(), buffer) == nullptr) return false;
  resolved = buffer;
  return true;
}

std::string linkText(const std::string& path) {
  std::vector<char> target(PATH_MAX + 1, '\0');
  const ssize_t n = ::readlink(path.c_str(), target.data(), PATH_MAX);
  return n > 0 ? std::string(target.data(), static_cast<std::size_t>(n)) : std::string("?");
}

}  // namespace

std::string prepareSaveDirectory(const std::string& directory, const std::string& label) {
  const auto fail = [&](const std::string& why) {
    return SavePathError(label + " '" + directory + "': " + why);
  };
  if (directory.empty()) throw fail("is empty; give a folder");
  struct stat info;
  if (::stat(directory.c_str(), &info) != 0) {
    if (errno != ENOENT) throw fail(std::string("stat: ") + std::strerror(errno));
    // As mkdir -p: each missing folder on the way.
    for (std::size_t slash = directory.find('/', 1);; slash = directory.find('/', slash + 1)) {
      const std::string part = directory.substr(0, slash);
      if (::mkdir(part.c_str(), 0775) != 0 && errno != EEXIST) {
        throw fail("cannot be made ('" + part + "': " + std::strerror(errno) + ")");
      }
      if (slash == std::string::npos) break;
    }
    if (::stat(directory.c_str(), &info) != 0) {
      throw fail(std::string("stat: ") + std::strerror(errno));
    }
  }
  if (!S_ISDIR(info.st_mode)) throw fail("is not a folder");
  std::string resolved;
  if (!realPath(directory, resolved)) {
    throw fail(std::string("cannot be resolved: ") + std::strerror(errno));
  }
  return resolved;
}

bool isWithinDirectory(const std::string& path, const std::string& directory) {
  if (directory == "/") return !path.empty() && path.front() == '/';
  return path == directory ||
         (path.size() > directory.size() && path.compare(0, directory.size(), directory) == 0 &&
          path[directory.size()] == '/');
}

std::string resolveSavePath(const std::string& path, const std::string& real_directory,
                            const std::string& label) {
  const auto fail = [&](const std::string& why) {
    return SavePathError("path '" + path + "' " + why);
  };
  const std::string within = label + " '" + real_directory + "'";
  if (path.empty() || path.front() != '/') {
    throw fail("is not absolute; give the full path of a file under " + within);
  }
  const std::size_t slash = path.rfind('/');
  const std::string folder = slash == 0 ? "/" : path.substr(0, slash);
  const std::string name = path.substr(slash + 1);
  if (name.empty() || name == "." || name == "..") throw fail("does not name a file");
  std::string real_folder;
  if (!realPath(folder, real_folder)) {
    throw fail("has a folder '" + folder + "' that cannot be resolved: " + std::strerror(errno));
  }
  if (!isWithinDirectory(real_folder, real_directory)) {
    throw fail("is outside " + within + " (its folder resolves to '" + real_folder +
               "'); maps are saved there or below");
  }
  const std::string file = (real_folder == "/" ? "" : real_folder) + "/" + name;
  struct stat info;
  if (::lstat(file.c_str(), &info) == 0 && S_ISLNK(info.st_mode)) {
    std::string target;
    if (!realPath(file, target)) {
      throw fail("is a symbolic link to '" + linkText(file) +
                 "', which does not exist; a link's target is never created");
    }
    if (!isWithinDirectory(target, real_directory)) {
      throw fail("is a symbolic link to '" + target + "', outside " + within);
    }
  }
  return file;
}

}  // namespace hdr_stereo
