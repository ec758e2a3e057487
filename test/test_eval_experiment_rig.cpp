// The experiments' technique names: what --techniques reads and the reports print.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/eval/experiment_rig.h"

namespace hdr_stereo::eval {
namespace {

TEST(ExperimentRig, TechniqueNamesRoundTrip) {
  std::vector<ExposureTechnique> all;
  for (const auto& entry : kTechniqueNames) {
    EXPECT_EQ(techniqueName(entry.value), entry.name);
    all.push_back(entry.value);
  }
  const std::string names = techniqueNames(all);
  EXPECT_EQ(names, "auto,fixed_dark,fixed_lit,fixed,paper,full_bracket,adaptive");
  EXPECT_EQ(parseTechniques(names), all);
}

TEST(ExperimentRig, AnUnknownTechniqueIsNamedWithTheKnownOnes) {
  try {
    parseTechniques("auto,best");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'best'"), std::string::npos) << what;
    EXPECT_NE(what.find("auto, fixed_dark, fixed_lit, fixed, paper, full_bracket, adaptive"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace hdr_stereo::eval
