#include "hdr_stereo/ros/parameters.h"

#include <algorithm>

namespace hdr_stereo_ros {

std::string choiceParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value, const std::vector<std::string>& allowed) {
  std::string value;
  nh.param(name, value, default_value);
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::ostringstream message;
    message << "parameter ~" << name << " = '" << value << "' is not one of:";
    for (const auto& choice : allowed) message << " " << choice;
    throw ParameterError(message.str());
  }
  return value;
}

}  // namespace hdr_stereo_ros
