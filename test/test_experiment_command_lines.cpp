// The experiment tools check their whole command line before they start: an
// unknown camera preset or a voxel size out of the mapper's range is refused,
// naming the flag, with no result folder made and nothing run.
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
  };
  for (const auto& c : cases) {
    const auto [status, output] =
        run(std::string("timeout 60 ") + c.tool + " --out " + out + " " + c.args);
    EXPECT_EQ(status, 1) << c.tool << " " << c.args << ": " << output;
    EXPECT_NE(output.find(c.named), std::string::npos) << c.tool << " " << c.args << ": " << output;
    EXPECT_FALSE(exists(out)) << c.tool << " " << c.args << " made " << out << " before refusing";
    ::rmdir(out.c_str());
  }
  for (const char* tool : {HDR_STEREO_DRIVE_EXPERIMENT, HDR_STEREO_CORNER_EXPERIMENT}) {
    const auto [status, output] = run(std::string(tool) + " --help");
    EXPECT_EQ(status, 0) << tool << ": " << output;
    EXPECT_NE(output.find("usage"), std::string::npos) << tool << ": " << output;
  }
}

}  // namespace
