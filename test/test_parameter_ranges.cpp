// The ranges cfg/*.cfg gives the nodes are the core's (exposure, stereo and
// mapping ranges tables): every numeric parameter of a .cfg file has a range in
// its core table with the same bounds, and every range of the table is in the
// .cfg file. The comparison itself is shown to fail on a difference.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "hdr_stereo/common/parameter_range.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/scheduler_ranges.h"
#include "hdr_stereo/mapping/mapper_params.h"
#include "hdr_stereo/mapping/mapper_ranges.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/matcher_ranges.h"

namespace hdr_stereo {
namespace {

using common::ParameterRange;

struct CfgParameter {
  double default_value, min, max;
};

// The numeric parameters of a .cfg file: gen.add("name", int_t|double_t, level,
// "description", default, min, max ...).
std::map<std::string, CfgParameter> cfgParameters(const std::string& text) {
  static const std::regex add(
      R"re(gen\.add\(\s*"(\w+)"\s*,\s*(?:int_t|double_t)\s*,\s*\w+\s*,\s*"(?:[^"\\]|\\.)*"\s*,)re"
      R"re(\s*([-+.\deE]+)\s*,\s*([-+.\deE]+)\s*,\s*([-+.\deE]+)\s*[,)])re");
  std::map<std::string, CfgParameter> parameters;
  for (std::sregex_iterator it(text.begin(), text.end(), add), end; it != end; ++it) {
    parameters[(*it)[1]] = {std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4])};
  }
  return parameters;
}

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// Every difference between a .cfg file's ranges and a core table, in words.
std::vector<std::string> differences(const std::string& cfg_name, const std::string& cfg_text,
                                     const std::vector<ParameterRange>& table) {
  std::vector<std::string> found;
  auto cfg = cfgParameters(cfg_text);
  for (const ParameterRange& range : table) {
    const auto it = cfg.find(range.name);
    if (it == cfg.end()) {
      found.push_back(std::string(range.name) + " has a core range but is not in " + cfg_name);
      continue;
    }
    if (it->second.min != range.min || it->second.max != range.max) {
      std::ostringstream text;
      text << range.name << " is [" << it->second.min << ", " << it->second.max << "] in "
           << cfg_name << " and [" << range.min << ", " << range.max << "] in the core";
      found.push_back(text.str());
    }
    cfg.erase(it);
  }
  for (const auto& [name, parameter] : cfg) {
    found.push_back(name + " is in " + cfg_name + " without a core range");
  }
  return found;
}

std::string cfgPath(const std::string& name) {
  return std::string(HDR_STEREO_SOURCE_DIR) + "/cfg/" + name;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

TEST(ParameterRanges, TheCfgFilesDeclareTheCoreRanges) {
  const std::vector<std::pair<std::string, std::vector<ParameterRange>>> files = {
      {"Camera.cfg", exposure::ranges::cameraConfigRanges()},
      {"Stereo.cfg", stereo::ranges::stereoConfigRanges()},
      {"Mapper.cfg", mapping::ranges::mapperConfigRanges()}};
  for (const auto& [name, table] : files) {
    const std::string text = readFile(cfgPath(name));
    ASSERT_FALSE(text.empty()) << cfgPath(name);
    ASSERT_GE(cfgParameters(text).size(), 4u) << "the parser read too few parameters of " << name;
    const auto found = differences("cfg/" + name, text, table);
    EXPECT_TRUE(found.empty()) << joined(found);
  }
}

TEST(ParameterRanges, TheCfgDefaultsAreInTheCoreRangesAndAreTheCoreDefaults) {
  const auto mapper = cfgParameters(readFile(cfgPath("Mapper.cfg")));
  ASSERT_EQ(mapper.count("max_range"), 1u);
  EXPECT_EQ(mapper.at("max_range").default_value, mapping::IntegrationParams().max_range);
  // The launch file's default is the same number.
  const std::string launch = readFile(std::string(HDR_STEREO_SOURCE_DIR) + "/launch/mapper.launch");
  std::smatch arg;
  ASSERT_TRUE(std::regex_search(launch, arg,
                                std::regex(R"re(<arg name="max_range" default="([-+.\deE]+)")re")))
      << "launch/mapper.launch has no max_range argument with a default";
  EXPECT_EQ(std::stod(arg[1]), mapping::IntegrationParams().max_range);
  for (const std::string name : {"Camera.cfg", "Stereo.cfg", "Mapper.cfg"}) {
    for (const auto& [parameter, cfg] : cfgParameters(readFile(cfgPath(name)))) {
      EXPECT_TRUE(cfg.default_value >= cfg.min && cfg.default_value <= cfg.max)
          << name << ": " << parameter;
    }
  }
  // The core's defaults pass the core's own checks.
  EXPECT_EQ(exposure::validate(exposure::SchedulerConfig{}), "");
  EXPECT_EQ(stereo::MatcherParams{}.validate(), "");
  EXPECT_EQ(mapping::IntegrationParams{}.validate(), "");
  EXPECT_EQ(mapping::OccupancyParams{}.validate(), "");
}

TEST(ParameterRanges, ADifferenceIsFound) {
  const std::string cfg =
      "gen.add(\"n_exposures\", int_t, 0, \"Settings, in \\\"a\\\" cycle\", 5, 1, 17)\n"
      "gen.add(\"probe_period\", double_t, 0, \"Time [s]\", 5.0, 0.5,\n    600.0)\n"
      "gen.add(\"extra\", int_t, 0, \"not in the core\", 1, 0, 2, edit_method=x)\n"
      "gen.add(\"flag\", bool_t, 0, \"not a number\", True)\n";
  const std::vector<ParameterRange> table = {
      {"n_exposures", 1, 16}, {"probe_period", 0.5, 600.0}, {"missing", 0, 1}};
  const auto found = differences("test.cfg", cfg, table);
  ASSERT_EQ(found.size(), 3u) << joined(found);
  EXPECT_EQ(found[0], "n_exposures is [1, 17] in test.cfg and [1, 16] in the core");
  EXPECT_EQ(found[1], "missing has a core range but is not in test.cfg");
  EXPECT_EQ(found[2], "extra is in test.cfg without a core range");
}

TEST(ParameterRanges, TheCoreRefusesWhatTheCfgRangeRefuses) {
  exposure::SchedulerConfig scheduler;
  scheduler.n_exposures = static_cast<int>(exposure::ranges::kNExposures.max) + 1;
  EXPECT_NE(exposure::validate(scheduler).find("n_exposures = 17 is outside [1, 16]"),
            std::string::npos)
      << exposure::validate(scheduler);
  stereo::MatcherParams matcher;
  matcher.speckle_size = static_cast<int>(stereo::ranges::kSpeckleSize.max) + 1;
  EXPECT_NE(matcher.validate().find("speckle_size = 1001 must lie in [0, 1000]"), std::string::npos)
      << matcher.validate();
  mapping::OccupancyParams occupancy;
  occupancy.resolution = mapping::ranges::kMapResolution.min / 2;
  EXPECT_NE(occupancy.validate().find("resolution = 0.0005 is outside [0.001, 100]"),
            std::string::npos)
      << occupancy.validate();
}

}  // namespace
}  // namespace hdr_stereo
