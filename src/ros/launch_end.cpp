#include "hdr_stereo/ros/launch_end.h"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

namespace hdr_stereo_ros {

bool endParentLaunch() {
  const pid_t parent = getppid();
  if (parent <= 1) return false;
  // /proc/<pid>/cmdline: the arguments, NUL-separated ("/usr/bin/python3",
  // "/usr/bin/roslaunch", ...).
  std::ifstream in("/proc/" + std::to_string(parent) + "/cmdline", std::ios::binary);
  const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string::size_type start = 0;
  bool roslaunch = false;
  while (start < cmdline.size()) {
    std::string::size_type end = cmdline.find('\0', start);
    if (end == std::string::npos) end = cmdline.size();
    const std::string arg = cmdline.substr(start, end - start);
    const std::string::size_type slash = arg.rfind('/');
    if (arg.substr(slash == std::string::npos ? 0 : slash + 1) == "roslaunch") roslaunch = true;
    start = end + 1;
  }
  return roslaunch && kill(parent, SIGINT) == 0;
}

}  // namespace hdr_stereo_ros
