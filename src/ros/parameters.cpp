#include "hdr_stereo/ros/parameters.h"

#include <XmlRpcValue.h>

#include <algorithm>

namespace hdr_stereo_ros {

namespace {

const char* typeName(XmlRpc::XmlRpcValue::Type type) {
  switch (type) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt:
      return "an int";
    case XmlRpc::XmlRpcValue::TypeDouble:
      return "a double";
    case XmlRpc::XmlRpcValue::TypeString:
      return "a string";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return "a value of another type";
  }
}

// The parameter's raw value if set; throws if it is set to another type than
// `expected` (TypeDouble also takes TypeInt).
bool rawParam(const ros::NodeHandle& nh, const std::string& name,
              XmlRpc::XmlRpcValue::Type expected, const char* expected_name,
              XmlRpc::XmlRpcValue& value) {
  if (!nh.getParam(name, value)) return false;
  const auto type = value.getType();
  if (type == expected ||
      (expected == XmlRpc::XmlRpcValue::TypeDouble && type == XmlRpc::XmlRpcValue::TypeInt)) {
    return true;
  }
  std::ostringstream shown;
  if (type == XmlRpc::XmlRpcValue::TypeString) {
    shown << "'" << static_cast<std::string>(value) << "'";
  } else {
    value.write(shown);
  }
  throw ParameterError("parameter ~" + name + " = " + shown.str() + " is " + typeName(type) +
                       ", not " + expected_name);
}

}  // namespace

int typedParam(const ros::NodeHandle& nh, const std::string& name, int default_value) {
  XmlRpc::XmlRpcValue value;
  if (!rawParam(nh, name, XmlRpc::XmlRpcValue::TypeInt, "an int", value)) return default_value;
  return static_cast<int>(value);
}

double typedParam(const ros::NodeHandle& nh, const std::string& name, double default_value) {
  XmlRpc::XmlRpcValue value;
  if (!rawParam(nh, name, XmlRpc::XmlRpcValue::TypeDouble, "a number", value)) {
    return default_value;
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(value);
  return static_cast<double>(value);
}

bool typedParam(const ros::NodeHandle& nh, const std::string& name, bool default_value) {
  XmlRpc::XmlRpcValue value;
  if (!rawParam(nh, name, XmlRpc::XmlRpcValue::TypeBoolean, "a bool (true or false)", value)) {
    return default_value;
  }
  return static_cast<bool>(value);
}

std::string typedParam(const ros::NodeHandle& nh, const std::string& name,
                       const std::string& default_value) {
  XmlRpc::XmlRpcValue value;
  if (!rawParam(nh, name, XmlRpc::XmlRpcValue::TypeString, "a string", value)) {
    return default_value;
  }
  return static_cast<std::string>(value);
}

std::string choiceParam(const ros::NodeHandle& nh, const std::string& name,
                        const std::string& default_value, const std::vector<std::string>& allowed) {
  const std::string value = typedParam(nh, name, default_value);
  if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::ostringstream message;
    message << "parameter ~" << name << " = '" << value << "' is not one of:";
    for (const auto& choice : allowed) message << " " << choice;
    throw ParameterError(message.str());
  }
  return value;
}

}  // namespace hdr_stereo_ros
