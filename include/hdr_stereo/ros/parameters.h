#pragma once

// Reading private parameters at node start: every bounded parameter is checked
// against its allowed range and rejected with its name, so a typo in a launch
// file stops the node with a clear message instead of running with nonsense.

#include <ros/node_handle.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdr_stereo_ros {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value of private parameter `name` (default if unset), which must lie in
// [min_value, max_value]; `unit` is only for the message.
template <typename T>
T boundedParam(const ros::NodeHandle& nh, const std::string& name, T default_value, T min_value,
               T max_value, const std::string& unit = "") {
  T value = default_value;
  nh.param(name, value, default_value);
  // Written as !(in range) so NaN is rejected too.
  if (!(value >= min_value && value <= max_value)) {
    std::ostringstream message;
    message << "parameter ~" << name << " = " << value << " is outside the allowed range ["
            << min_value << ", " << max_value << "]" << (unit.empty() ? "" : " " + unit);
    throw ParameterError(message.str());
  }
  return value;
}

// The value of string parameter `name`, which must be one of `allowed`.
std::string choiceParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value, const std::vector<std::string>& allowed);

}  // namespace hdr_stereo_ros
