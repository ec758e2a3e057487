#include "hdr_stereo/common/enum_names.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hdr_stereo::common {
namespace {

enum class Colour { kRed, kGreen, kBlue };

constexpr std::array kColourNames{
    EnumName<Colour>{Colour::kRed, "red"},
    EnumName<Colour>{Colour::kGreen, "green"},
};

TEST(EnumNames, EveryNameRoundTrips) {
  for (const auto& entry : kColourNames) {
    EXPECT_EQ(findEnum(kColourNames, entry.name), entry.value);
    EXPECT_STREQ(enumName(kColourNames, entry.value), entry.name);
  }
  EXPECT_FALSE(findEnum(kColourNames, "Red").has_value());
  EXPECT_FALSE(findEnum(kColourNames, "").has_value());
}

TEST(EnumNames, AValueWithoutANameGetsTheFallback) {
  EXPECT_STREQ(enumName(kColourNames, Colour::kBlue), "unknown");
  EXPECT_STREQ(enumName(kColourNames, Colour::kBlue, "?"), "?");
}

TEST(EnumNames, AnUnknownNameIsRefusedNamingParameterValueAndChoices) {
  EXPECT_EQ(parseEnum(kColourNames, "colour", "green"), Colour::kGreen);
  EXPECT_EQ(enumNames(kColourNames), "red, green");
  EXPECT_EQ(enumNameList(kColourNames), (std::vector<std::string>{"red", "green"}));
  try {
    parseEnum(kColourNames, "colour", "blue");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "colour 'blue' is not one of: red, green");
  }
}

}  // namespace
}  // namespace hdr_stereo::common
