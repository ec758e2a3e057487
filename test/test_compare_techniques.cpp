// The drives' evaluation end to end on a small run (shadow_obstacle at
// 320x240 on the ideal camera): drive_experiment's range bands add up to the
// map's own numbers, and tools/compare_techniques, over two draws of one
// run, prints its verdict table and a last-line JSON with every key, and
// resumes from its cache.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.h"

namespace {

const std::string kTool = HDR_STEREO_DRIVE_EXPERIMENT;
const std::string kCompare = std::string(HDR_STEREO_SOURCE_DIR) + "/tools/compare_techniques";
const std::string kSmall = " --scenes shadow_obstacle --camera ideal --width 320 --height 240";

// Runs `command` (its own redirections kept), returns its output; `status`
// gets the exit status.
std::string run(const std::string& command, int* status) {
  const auto [code, output] = hdr_stereo::test::runCaptured("(" + command + ")");
  *status = code;
  return output;
}

std::string lastLine(const std::string& text) {
  std::string trimmed = text;
  while (!trimmed.empty() && trimmed.back() == '\n') trimmed.pop_back();
  const size_t newline = trimmed.rfind('\n');
  return newline == std::string::npos ? trimmed : trimmed.substr(newline + 1);
}

std::string tempDir() {
  char pattern[] = "/tmp/test_compare_techniques_XXXXXX";
  return mkdtemp(pattern);
}

const std::string kNumber = "(-?[0-9.eE+-]+)";

struct Band {
  double map_voxels, precision, reference_voxels, recall;
};

// The bands of `technique` in a drive_experiment JSON, in order, by name.
std::vector<Band> bandsOf(const std::string& json, const std::vector<std::string>& names) {
  std::vector<Band> bands;
  for (const auto& name : names) {
    const std::regex entry("\"" + name + "\": \\{\"map_voxels\": " + kNumber +
                           ", \"precision\": " + kNumber + ", \"reference_voxels\": " + kNumber +
                           ", \"recall\": " + kNumber + "\\}");
    std::smatch m;
    if (!std::regex_search(json, m, entry)) {
      ADD_FAILURE() << "band " << name << " missing in " << json;
      return {};
    }
    bands.push_back({std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])});
  }
  return bands;
}

// The bands add up: their map voxels are the voxel fill, and the map's
// precision and recall are the bands' weighted by their voxels.
void expectBandsAddUp(const std::string& json, const std::vector<std::string>& names) {
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m,
                                std::regex("\"voxel_fill\": " + kNumber + ", \"precision\": " +
                                           kNumber + ", \"recall\": " + kNumber)))
      << json;
  const double fill = std::stod(m[1]), precision = std::stod(m[2]), recall = std::stod(m[3]);
  const auto bands = bandsOf(json, names);
  ASSERT_EQ(bands.size(), names.size());
  double map = 0, reference = 0, right = 0, found = 0;
  for (const auto& b : bands) {
    EXPECT_GE(b.precision, 0.0);
    EXPECT_LE(b.precision, 1.0);
    EXPECT_GE(b.recall, 0.0);
    EXPECT_LE(b.recall, 1.0);
    map += b.map_voxels;
    reference += b.reference_voxels;
    right += b.precision * b.map_voxels;
    found += b.recall * b.reference_voxels;
  }
  EXPECT_EQ(map, fill) << json;
  ASSERT_GT(map, 0) << json;
  ASSERT_GT(reference, 0) << json;
  // Each band's share is rounded to 4 digits.
  EXPECT_NEAR(right / map, precision, 1e-3) << json;
  EXPECT_NEAR(found / reference, recall, 1e-3) << json;
}

TEST(DriveExperiment, RangeBandsAddUpToTheMapAndFollowMaxRange) {
  const std::string out = tempDir();
  int status = -1;
  const std::string output = run(
      kTool + kSmall + " --techniques auto --max-range 20 --out " + out + " 2>/dev/null", &status);
  std::ifstream table_file(out + "/table2.md");
  std::stringstream table;
  table << table_file.rdbuf();
  std::system(("rm -rf '" + out + "'").c_str());
  ASSERT_EQ(status, 0) << output;
  // A range past 15 m adds its own band; the truth follows the range.
  EXPECT_NE(table.str().find("| <8 m | 8-10 m | 10-12 m | 12-15 m | 15-20 m |"), std::string::npos)
      << table.str();
  EXPECT_NE(table.str().find("map range 20.00 m"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("sees within 20.00 m"), std::string::npos) << table.str();
  expectBandsAddUp(lastLine(output), {"<8", "8-10", "10-12", "12-15", "15-20"});
}

TEST(DriveExperiment, RefusesABadMaxRangeByName) {
  int status = -1;
  const std::string out = run(kTool + " --max-range 0.1 --out /tmp 2>&1", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--max-range"), std::string::npos) << out;
  EXPECT_NE(out.find("max_range"), std::string::npos) << out;
}

TEST(CompareTechniques, VerdictTableAndJsonOverTwoDrawsResumingFromItsCache) {
  const std::string dir = tempDir();
  const std::string command = "/usr/bin/python3 " + kCompare +
                              " --compare full_bracket:auto --cameras ideal"
                              " --scenes shadow_obstacle --seeds 1,2 --offsets 0 --tool " +
                              kTool + " --drive-args '--width 320 --height 240' --cache " + dir +
                              "/cache --out " + dir + "/out";
  int status = -1;
  const std::string first = run(command + " 2>" + dir + "/first.err", &status);
  ASSERT_EQ(status, 0) << first;
  // Again: every draw from the cache, the same verdict.
  const std::string second = run(command + " 2>" + dir + "/second.err", &status);
  ASSERT_EQ(status, 0) << second;
  std::ifstream err_file(dir + "/second.err");
  std::stringstream err;
  err << err_file.rdbuf();
  // With a third seed asked for and --available: nothing run, the two draws judged.
  std::string available = command;
  available.replace(available.find("--seeds 1,2"), 11, "--seeds 1,2,3 --available");
  const std::string third = run(available + " 2>/dev/null", &status);
  EXPECT_EQ(status, 0) << third;
  // One draw's cached result, as drive_experiment wrote it.
  std::string cached;
  {
    const std::string found = run("find " + dir + "/cache -name auto.json | head -1", &status);
    std::ifstream file(lastLine(found));
    std::stringstream text;
    text << file.rdbuf();
    cached = text.str();
  }
  std::system(("rm -rf '" + dir + "'").c_str());

  EXPECT_NE(err.str().find("0 of 2 drive_experiment runs to do"), std::string::npos) << err.str();
  EXPECT_EQ(lastLine(first), lastLine(second));
  EXPECT_EQ(lastLine(first), lastLine(third));
  expectBandsAddUp(cached, {"<8", "8-10", "10-12", "12-15"});

  // The table: the claim, its run, a verdict, and the warning of too few draws.
  EXPECT_NE(first.find("## full_bracket vs auto: holds on "), std::string::npos) << first;
  EXPECT_TRUE(std::regex_search(first, std::regex("\\| ideal \\| shadow_obstacle \\| .*\\| "
                                                  "(holds|fails|not shown) \\|")))
      << first;
  EXPECT_NE(first.find("not a protocol verdict"), std::string::npos) << first;

  // The JSON: draws, margins and per run each measure's difference and bounds.
  const std::string json = lastLine(first);
  EXPECT_NE(json.find("\"draws\": 2, \"protocol_draws\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"margins\": {\"recall\": -0.01, \"precision\": -0.02}"), std::string::npos)
      << json;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      json, m,
      std::regex(
          "\"ideal shadow_obstacle\": \\{\"verdict\": \"(holds|fails|not shown)\", "
          "\"p_holm\": " +
          kNumber + ", \"recall\": \\{\"mean_diff\": " + kNumber + ", \"lower_bound\": " + kNumber +
          ", \"upper_bound\": " + kNumber + ", \"a\": " + kNumber + ", \"b\": " + kNumber +
          ", \"differences\": \\[[^\\]]*\\]\\}, \"precision\": \\{\"mean_diff\": " + kNumber +
          ", \"lower_bound\": " + kNumber)))
      << json;
  const double p = std::stod(m[2]), mean = std::stod(m[3]), lower = std::stod(m[4]),
               upper = std::stod(m[5]), a = std::stod(m[6]), b = std::stod(m[7]);
  EXPECT_GE(p, 0.0);
  EXPECT_LE(p, 1.0);
  EXPECT_LE(lower, mean);
  EXPECT_GE(upper, mean);
  EXPECT_NEAR(mean, a - b, 2e-4);
  EXPECT_LE(std::stod(m[9]), std::stod(m[8]));
}

TEST(CompareTechniques, RefusesAnUnknownTechniqueAndTooFewDrawsByName) {
  int status = -1;
  std::string out =
      run("/usr/bin/python3 " + kCompare + " --compare full_bracket:car 2>&1", &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--compare 'full_bracket:car'"), std::string::npos) << out;
  out = run("/usr/bin/python3 " + kCompare + " --compare adaptive:auto --seeds 1 --offsets 0 2>&1",
            &status);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("1 draw"), std::string::npos) << out;
}

// The t quantiles the bounds rest on, against tabled values, and Holm's
// adjusted p-values on a hand-worked case.
TEST(CompareTechniques, StatisticsMatchTheTables) {
  int status = -1;
  const std::string out =
      run("cd " + std::string(HDR_STEREO_SOURCE_DIR) +
              "/tools && /usr/bin/python3 -c 'import noninferiority as n; "
              "print(round(n.t_quantile(0.95, 19), 4), round(n.t_quantile(0.95, 4), 4), "
              "round(n.t_quantile(0.99, 9), 4), [round(p, 4) for p in n.holm([0.01, 0.04, 0.03, "
              "0.005])])' 2>&1",
          &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(out, "1.7291 2.1318 2.8214 [0.03, 0.06, 0.06, 0.02]\n");
}

}  // namespace
