#pragma once

// Child processes for the tests that run a node or a ROS tool: one command run
// to its end with its output kept, or one program started in the background.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace hdr_stereo::test {

// Runs `command` through the shell; returns the exit status (-1 when it did
// not exit normally or could not start) and its standard output (stderr goes
// where the command sends it: add "2>&1" to keep it too, or use runCaptured).
inline std::pair<int, std::string> runStdout(const std::string& command) {
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  char buffer[512];
  while (pipe && std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  const int status = pipe ? ::pclose(pipe) : -1;
  return {status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// The same with stdout and stderr together.
inline std::pair<int, std::string> runCaptured(const std::string& command) {
  return runStdout(command + " 2>&1");
}

// Starts `args` (args[0] looked up on PATH) in the background; its pid (the
// child exits 127 when the program cannot be run).
inline pid_t startProcess(std::vector<std::string> args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace hdr_stereo::test
