// The experiment and scene tools check their whole command line before they
// start: an unknown camera preset, a voxel size out of the mapper's range, a
// number that is not one, an unknown option, a missing data folder are
// refused by name, with no result folder made and nothing run; --help prints
// the usage.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>

namespace {

std::pair<int, std::string> run(const std::string& command) {
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  std::string output;
  char buffer[512];
  while (pipe && std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pipe ? ::pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

bool exists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

struct Case {
  const char* tool;
  const char* args;
  const char* named;  // what the refusal names
};

TEST(ExperimentCommandLines, BadValuesAreRefusedBeforeAnyWork) {
  const std::string out = "/tmp/hdr_stereo_cli_" + std::to_string(::getpid());
  const Case cases[] = {
      {HDR_STEREO_DRIVE_EXPERIMENT, "--camera foo", "camera preset 'foo'"},
      {HDR_STEREO_DRIVE_EXPERIMENT, "--resolution -1", "--resolution"},
      {HDR_STEREO_DRIVE_EXPERIMENT, "--width 0", "--width 0"},
      {HDR_STEREO_CORNER_EXPERIMENT, "--camera foo", "camera preset 'foo'"},
      {HDR_STEREO_DRIVE_EXPERIMENT, "--auto-targets 0.18,2", "'2' is not a target in [0.01, 0.9]"},
      {HDR_STEREO_DRIVE_EXPERIMENT, "--auto-metering spot", "--auto-metering 'spot'"},
      {HDR_STEREO_CORNER_EXPERIMENT, "--auto-targets 0.3,0.3", "0.3 given twice"},
      {HDR_STEREO_CORNER_EXPERIMENT, "--auto-metering spot", "--auto-metering 'spot'"},
  };
  for (const auto& c : cases) {
    const auto [status, output] =
        run(std::string("timeout 60 ") + c.tool + " --out " + out + " " + c.args);
    EXPECT_EQ(status, 1) << c.tool << " " << c.args << ": " << output;
    EXPECT_NE(output.find(c.named), std::string::npos) << c.tool << " " << c.args << ": " << output;
    EXPECT_FALSE(exists(out)) << c.tool << " " << c.args << " made " << out << " before refusing";
    ::rmdir(out.c_str());
  }
  // The scene tools: numbers that are not numbers, unknown options, and --help.
  const Case scene_tools[] = {
      {HDR_STEREO_SIM_SNAPSHOT, "scenes/corner_lamp.yaml /tmp/x 5ms", "shutter_s = '5ms'"},
      {HDR_STEREO_SIM_SNAPSHOT, "scenes/corner_lamp.yaml /tmp/x 0", "must be > 0"},
      {HDR_STEREO_SIM_SNAPSHOT, "--bogus scenes/corner_lamp.yaml /tmp/x", "unknown option --bogus"},
      {HDR_STEREO_SIM_DOC_IMAGES, "/tmp/x /nonexistent", "/nonexistent/Art/view1.png"},
      {HDR_STEREO_SIM_DOC_IMAGES, "--bogus", "unknown option --bogus"},
  };
  for (const auto& c : scene_tools) {
    const auto [status, output] = run(std::string("timeout 60 ") + c.tool + " " + c.args);
    EXPECT_EQ(status, 2) << c.tool << " " << c.args << ": " << output;
    EXPECT_NE(output.find(c.named), std::string::npos) << c.tool << " " << c.args << ": " << output;
  }
  for (const char* tool : {HDR_STEREO_DRIVE_EXPERIMENT, HDR_STEREO_CORNER_EXPERIMENT,
                           HDR_STEREO_SIM_SNAPSHOT, HDR_STEREO_SIM_DOC_IMAGES}) {
    const auto [status, output] = run(std::string(tool) + " --help");
    EXPECT_EQ(status, 0) << tool << ": " << output;
    EXPECT_NE(output.find("usage"), std::string::npos) << tool << ": " << output;
  }
}

}  // namespace
