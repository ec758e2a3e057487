#pragma once

// Reading private parameters at node start: every parameter is checked for
// its type (a string where a number belongs is an error, not the default) and
// every bounded one against its allowed range, and rejected with its name,
// value and range, so a typo in a launch file stops the node with a clear
// message instead of running with nonsense.

#include <ros/node_handle.h>

#include <boost/any.hpp>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdr_stereo_ros {

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value of private parameter `name`, or `default_value` if it is unset.
// Throws ParameterError naming the parameter, what it holds and the type
// expected when it is set to another type (an int is taken for a double).
int typedParam(const ros::NodeHandle& nh, const std::string& name, int default_value);
double typedParam(const ros::NodeHandle& nh, const std::string& name, double default_value);
bool typedParam(const ros::NodeHandle& nh, const std::string& name, bool default_value);
std::string typedParam(const ros::NodeHandle& nh, const std::string& name,
                       const std::string& default_value);
inline std::string typedParam(const ros::NodeHandle& nh, const std::string& name,
                              const char* default_value) {
  return typedParam(nh, name, std::string(default_value));
}

// "parameter ~name = value is outside the allowed range [min, max] unit".
template <typename T>
std::string rangeMessage(const std::string& name, T value, T min_value, T max_value,
                         const std::string& unit) {
  std::ostringstream message;
  message << "parameter ~" << name << " = " << value << " is outside the allowed range ["
          << min_value << ", " << max_value << "]" << (unit.empty() ? "" : " " + unit);
  return message.str();
}

// The value of private parameter `name` (default if unset), which must be of
// type T and lie in [min_value, max_value]; `unit` is only for the message.
template <typename T>
T boundedParam(const ros::NodeHandle& nh, const std::string& name, T default_value, T min_value,
               T max_value, const std::string& unit = "") {
  const T value = typedParam(nh, name, default_value);
  // Written as !(in range) so NaN is rejected too.
  if (!(value >= min_value && value <= max_value)) {
    throw ParameterError(rangeMessage(name, value, min_value, max_value, unit));
  }
  return value;
}

// The value of string parameter `name`, which must be one of `allowed`.
std::string choiceParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value, const std::vector<std::string>& allowed);

}  // namespace hdr_stereo_ros

namespace hdr_stereo_ros {

// The first number of a dynamic_reconfigure Config (generated from cfg/*.cfg,
// the one place ranges are declared) outside its declared range, as
// rangeMessage says it, or "" when all are in range. dynamic_reconfigure
// clamps a request into range, but NaN passes its clamp: this catches it.
template <class Config>
std::string configRangeError(const Config& config) {
  static const Config lo = Config::__getMin__();
  static const Config hi = Config::__getMax__();
  for (const auto& description : Config::__getParamDescriptions__()) {
    boost::any value, low, high;
    description->getValue(config, value);
    description->getValue(lo, low);
    description->getValue(hi, high);
    if (description->type == "double") {
      const double v = boost::any_cast<double>(value);
      const double l = boost::any_cast<double>(low), h = boost::any_cast<double>(high);
      if (!(v >= l && v <= h)) return rangeMessage(description->name, v, l, h, "");
    } else if (description->type == "int") {
      const int v = boost::any_cast<int>(value);
      const int l = boost::any_cast<int>(low), h = boost::any_cast<int>(high);
      if (!(v >= l && v <= h)) return rangeMessage(description->name, v, l, h, "");
    }
  }
  return "";
}

}  // namespace hdr_stereo_ros
