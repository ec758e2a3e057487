#pragma once

// The experiment tools' command line and output conventions, in one place:
// `--flag value` options declared once with the variable they set (so the
// settings a run used can be printed from those variables), --help, an unknown
// flag refused by name; progress lines on stderr; and the one JSON object every
// tool prints as its last line.

#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <type_traits>
#include <vector>

#include "hdr_stereo/common/parameter_range.h"

namespace hdr_stereo::eval {

class CommandLine {
 public:
  // `usage`: the text --help prints (the tool's usage lines).
  CommandLine(std::string tool, std::string usage);

  // `--flag value` into `*target` (a number must parse whole, or the flag is named).
  CommandLine& option(const std::string& flag, std::string* target);
  CommandLine& option(const std::string& flag, double* target);
  CommandLine& option(const std::string& flag, int* target);
  // `--flag value` handed to `set`; `show` gives the value in use, for settings().
  CommandLine& option(const std::string& flag, std::function<void(const std::string&)> set,
                      std::function<std::string()> show);
  // `--flag value` into `*target` through `parse` (it throws on a bad value);
  // `show` writes it back, for settings(). E.g. a comma list: splitList, joinList.
  template <typename T>
  CommandLine& option(const std::string& flag, T* target, T (*parse)(const std::string&),
                      std::string (*show)(const T&)) {
    return option(
        flag, [target, parse](const std::string& v) { *target = parse(v); },
        [target, show] { return show(*target); });
  }
  // `--flag` alone sets `*target`.
  CommandLine& flag(const std::string& flag, bool* target);
  // Arguments that do not start with '-' (without this they are refused).
  CommandLine& positional(std::vector<std::string>* targets);

  // Parses argv[1..]. Returns false after printing the usage for -h/--help (the
  // tool then exits 0). Throws std::invalid_argument for an unknown flag (naming
  // it and the known ones), a missing value or a value that is not a number.
  bool parse(int argc, char** argv) const;

  // Every option with the value it holds now ("--out results/corner --camera
  // realistic ..."): after parse(), the settings the run uses.
  std::string settings() const;

 private:
  struct Flag {
    std::string name;
    bool takes_value = true;
    std::function<void(const std::string&)> set;
    std::function<std::string()> show;
  };
  std::string tool_;
  std::string usage_;
  std::vector<Flag> flags_;
  std::vector<std::string>* positional_ = nullptr;
};

// Progress of a long run on stderr: "<tool>: [k/n] <what> (<s> s)", the time
// since the Progress was made.
class Progress {
 public:
  Progress(std::string tool, int total);
  void step(const std::string& what);

 private:
  std::string tool_;
  int total_;
  int done_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// One JSON object, key by key, in the order added. Numbers with `digits`
// significant digits; non-finite ones as null.
class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value, int digits = 6);
  template <typename Integer, std::enable_if_t<std::is_integral_v<Integer>, int> = 0>
  JsonObject& add(const std::string& key, Integer value) {
    return addRaw(key, std::to_string(value));
  }
  JsonObject& add(const std::string& key, const std::vector<double>& values, int digits = 6);
  JsonObject& add(const std::string& key, const JsonObject& object);
  JsonObject& addText(const std::string& key, const std::string& text);
  // `json` is already JSON (an object, an array, a number).
  JsonObject& addRaw(const std::string& key, const std::string& json);
  bool empty() const { return members_.empty(); }
  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;
};

// A JSON number with `digits` significant digits; null when not finite.
std::string jsonNumber(double value, int digits = 6);

// Throws std::invalid_argument "<flag> <value> is outside [min, max]" (and the
// unit) when `value` is outside `range` (NaN is outside); `range.name` is the flag.
void checkFlag(const common::ParameterRange& range, double value, const std::string& unit = "");

// Settings of a sweep over the full exposure range (a tool's fixed-exposure
// candidates or oracle): from every fifth setting (21) to every one (101).
inline constexpr int kMinSweepSettings = 21;
inline constexpr int kMaxSweepSettings = 101;

// The experiment tools' main(), in one place: `commandLine(&options)` declares
// the flags, --help prints the usage and exits 0, `validate(options)` refuses
// what the tool cannot run (std::invalid_argument naming the flag), and
// `run(options, line)` is the tool, returning its exit status. Whatever is
// thrown is printed as "<tool>: <what>" on stderr, exit status 1.
template <typename Options, typename Run>
int runTool(const std::string& tool, int argc, char** argv, CommandLine (*commandLine)(Options*),
            void (*validate)(const Options&), Run run) {
  try {
    Options options;
    const CommandLine line = commandLine(&options);
    if (!line.parse(argc, argv)) return 0;
    validate(options);
    return run(options, line);
  } catch (const std::exception& error) {
    std::cerr << tool << ": " << error.what() << "\n";
    return 1;
  }
}

}  // namespace hdr_stereo::eval
