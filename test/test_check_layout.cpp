// scripts/check_layout on this source tree, and on small trees that break each
// of its rules (so that a check that passes is a check that can fail): which
// module may include which, and no tracker numbers in the package's files.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "child_process.h"

namespace fs = std::filesystem;

namespace {

const std::string kScript = std::string(HDR_STEREO_SOURCE_DIR) + "/scripts/check_layout";

// A scratch source tree with the folder include/hdr_stereo (the script refuses
// a root without it), removed at the end of the test.
class ScratchTree {
 public:
  ScratchTree() {
    std::string pattern = (fs::temp_directory_path() / "check_layout_XXXXXX").string();
    root_ = ::mkdtemp(pattern.data());
    fs::create_directories(root_ / "include" / "hdr_stereo");
  }
  ~ScratchTree() { fs::remove_all(root_); }
  void write(const std::string& relative, const std::string& text) const {
    fs::create_directories((root_ / relative).parent_path());
    std::ofstream(root_ / relative) << text;
  }
  std::string root() const { return root_.string(); }

 private:
  fs::path root_;
};

}  // namespace

TEST(CheckLayout, ThisTreeFollowsTheRules) {
  const auto [status, output] = hdr_stereo::test::runCaptured(kScript + " " HDR_STEREO_SOURCE_DIR);
  EXPECT_EQ(status, 0) << output;
}

TEST(CheckLayout, ACoreModuleIncludingEvalOrSimFails) {
  for (const std::string module : {"mapping", "stereo", "exposure", "common"}) {
    for (const std::string lab : {"eval", "sim"}) {
      for (const std::string& place :
           {"include/hdr_stereo/" + module + "/wrong.h", "src/" + module + "/wrong.cpp"}) {
        ScratchTree tree;
        tree.write(place, "#pragma once\n\n#include \"hdr_stereo/" + lab + "/anything.h\"\n");
        const auto [status, output] = hdr_stereo::test::runCaptured(kScript + " " + tree.root());
        EXPECT_EQ(status, 1) << place << " including " << lab << "/: " << output;
        EXPECT_NE(output.find(place + ":3: the " + module + " module includes hdr_stereo/" + lab),
                  std::string::npos)
            << output;
      }
    }
  }
}

TEST(CheckLayout, TheSimulatedCameraMayIncludeSimButNoModuleIncludesEvalOrRos) {
  ScratchTree allowed;
  allowed.write("src/camera/sim.cpp", "#include \"hdr_stereo/sim/scene.h\"\n");
  allowed.write("src/eval/rig.cpp", "#include \"hdr_stereo/sim/scene.h\"\n");
  EXPECT_EQ(hdr_stereo::test::runCaptured(kScript + " " + allowed.root()).first, 0);

  for (const std::string bad :
       {"src/camera/a.cpp|hdr_stereo/eval/experiment_rig.h",
        "src/sim/a.cpp|hdr_stereo/eval/run_summary.h", "include/hdr_stereo/stereo/a.h|ros/ros.h",
        "src/exposure/a.cpp|hdr_stereo/ros/parameters.h"}) {
    const std::string file = bad.substr(0, bad.find('|'));
    const std::string header = bad.substr(bad.find('|') + 1);
    ScratchTree tree;
    tree.write(file, "#include <" + header + ">\n");
    const auto [status, output] = hdr_stereo::test::runCaptured(kScript + " " + tree.root());
    EXPECT_EQ(status, 1) << file << " including " << header << ": " << output;
    EXPECT_NE(output.find(file + ":1:"), std::string::npos) << output;
  }
}

TEST(CheckLayout, AnIssueNumberOrAStopNumberAnywhereFails) {
  // Built from parts, so that this file does not cite one itself.
  const std::string issue = std::string("Iss") + "ue";
  const std::string stop = std::string("st") + "op";
  for (const auto& [file, text] : std::vector<std::pair<std::string, std::string>>{
           {"src/stereo/a.cpp", "// the fix of " + issue + " 14.3\n"},
           {"doc/results/history.md", "Tried at " + stop + " 27 and not kept.\n"},
           {"scripts/run_thing", "# see " + issue + "s #12\n"},
           {"README.md", "text\n(" + issue + " 4's acceptance)\n"}}) {
    ScratchTree tree;
    tree.write(file, text);
    const auto [status, output] = hdr_stereo::test::runCaptured(kScript + " " + tree.root());
    EXPECT_EQ(status, 1) << file << ": " << output;
    EXPECT_NE(output.find(file + ":"), std::string::npos) << output;
  }
  ScratchTree fine;
  fine.write("doc/a.md", "Numbers without a tracker: " + stop + "s at 3 frames, " + issue +
                             "d to 2 cameras; a build folder is not ours.\n");
  fine.write("build/x.md", issue + " 3\n");
  EXPECT_EQ(hdr_stereo::test::runCaptured(kScript + " " + fine.root()).first, 0)
      << hdr_stereo::test::runCaptured(kScript + " " + fine.root()).second;
}

TEST(CheckLayout, ARootThatIsNotTheSourceTreeIsRefused) {
  const auto [status, output] = hdr_stereo::test::runCaptured(kScript + " /nonexistent");
  EXPECT_EQ(status, 2) << output;
  EXPECT_NE(output.find("/nonexistent has no include/hdr_stereo"), std::string::npos) << output;
}
