#pragma once

// One parameter's allowed range, declared once. Each module keeps its table
// (exposure/scheduler_ranges.h, stereo/matcher_ranges.h,
// mapping/mapper_ranges.h); the core's validate() checks against it, and the
// ranges cfg/*.cfg gives the nodes are the same numbers (test_parameter_ranges
// reads both and fails on a difference).

#include <sstream>
#include <string>

namespace hdr_stereo::common {

struct ParameterRange {
  const char* name;  // as cfg/*.cfg and the node's parameter call it
  double min;
  double max;
};

// "" when min <= value <= max; else "name = value is outside [min, max]" and
// " unit" if one is given. NaN is outside every range.
template <typename T>
std::string outsideRange(const char* name, T value, T min, T max, const std::string& unit = "") {
  if (value >= min && value <= max) return "";
  std::ostringstream message;
  message << name << " = " << value << " is outside [" << min << ", " << max << "]"
          << (unit.empty() ? "" : " " + unit);
  return message.str();
}

// The same against a range of the table, its bounds shown as T (an int range
// as ints).
template <typename T>
std::string outsideRange(const ParameterRange& range, T value, const std::string& unit = "") {
  return outsideRange(range.name, value, static_cast<T>(range.min), static_cast<T>(range.max),
                      unit);
}

}  // namespace hdr_stereo::common
