#pragma once

// The names of an enum's values, declared once as a table beside the enum
// (`inline constexpr std::array kFooNames{EnumName<Foo>{Foo::kA, "a"}, ...}`),
// and the lookups both ways with one error message for a name not in it:
// "<parameter> '<value>' is not one of: a, b, c" (names in table order).

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdr_stereo::common {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The value named `name`, empty if none is.
template <typename Enum, size_t N>
std::optional<Enum> findEnum(const std::array<EnumName<Enum>, N>& table, const std::string& name) {
  for (const auto& entry : table) {
    if (name == entry.name) return entry.value;
  }
  return std::nullopt;
}

// The name of `value`, `unknown` if the table has none.
template <typename Enum, size_t N>
const char* enumName(const std::array<EnumName<Enum>, N>& table, Enum value,
                     const char* unknown = "unknown") {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return unknown;
}

// The table's names in its order, joined by ", ".
template <typename Enum, size_t N>
std::string enumNames(const std::array<EnumName<Enum>, N>& table) {
  std::string names;
  for (const auto& entry : table) names += (names.empty() ? "" : ", ") + std::string(entry.name);
  return names;
}

// The table's names in its order (for a parameter reader's allowed choices).
template <typename Enum, size_t N>
std::vector<std::string> enumNameList(const std::array<EnumName<Enum>, N>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

// "<parameter> '<value>' is not one of: <names>".
template <typename Enum, size_t N>
std::string unknownEnumMessage(const std::array<EnumName<Enum>, N>& table,
                               const std::string& parameter, const std::string& value) {
  return parameter + " '" + value + "' is not one of: " + enumNames(table);
}

// The value named `name`; throws std::invalid_argument(unknownEnumMessage) if
// none is.
template <typename Enum, size_t N>
Enum parseEnum(const std::array<EnumName<Enum>, N>& table, const std::string& parameter,
               const std::string& name) {
  if (const auto value = findEnum(table, name)) return *value;
  throw std::invalid_argument(unknownEnumMessage(table, parameter, name));
}

}  // namespace hdr_stereo::common
