#include "hdr_stereo/eval/experiment_cli.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace hdr_stereo::eval {

namespace {

// A JSON string literal of `text`.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

template <typename Number>
Number parseNumber(const std::string& flag, const std::string& text,
                   Number (*convert)(const std::string&, size_t*)) {
  size_t used = 0;
  Number value{};
  try {
    value = convert(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw std::invalid_argument(flag + " '" + text + "' is not a number");
  }
  return value;
}

double toDouble(const std::string& text, size_t* used) {
  return std::stod(text, used);
}
int toInt(const std::string& text, size_t* used) {
  return std::stoi(text, used);
}

}  // namespace

CommandLine::CommandLine(std::string tool, std::string usage)
    : tool_(std::move(tool)), usage_(std::move(usage)) {}

CommandLine& CommandLine::option(const std::string& flag, std::string* target) {
  return option(
      flag, [target](const std::string& v) { *target = v; }, [target] { return *target; });
}

CommandLine& CommandLine::option(const std::string& flag, double* target) {
  return option(
      flag, [flag, target](const std::string& v) { *target = parseNumber(flag, v, toDouble); },
      [target] { return jsonNumber(*target); });
}

CommandLine& CommandLine::option(const std::string& flag, int* target) {
  return option(
      flag, [flag, target](const std::string& v) { *target = parseNumber(flag, v, toInt); },
      [target] { return std::to_string(*target); });
}

CommandLine& CommandLine::option(const std::string& flag,
                                 std::function<void(const std::string&)> set,
                                 std::function<std::string()> show) {
  flags_.push_back({flag, true, std::move(set), std::move(show)});
  return *this;
}

CommandLine& CommandLine::flag(const std::string& flag, bool* target) {
  flags_.push_back({flag, false, [target](const std::string&) { *target = true; },
                    [target] { return std::string(*target ? "on" : "off"); }});
  return *this;
}

CommandLine& CommandLine::positional(std::vector<std::string>* targets) {
  positional_ = targets;
  return *this;
}

bool CommandLine::parse(int argc, char** argv) const {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << usage_ << std::endl;
      return false;
    }
    if (positional_ && (arg.empty() || arg[0] != '-')) {
      positional_->push_back(arg);
      continue;
    }
    const Flag* known = nullptr;
    for (const Flag& f : flags_) {
      if (f.name == arg) known = &f;
    }
    if (!known) {
      std::string names;
      for (const Flag& f : flags_) names += (names.empty() ? "" : " ") + f.name;
      throw std::invalid_argument("unknown argument " + arg + " (known: " + names + " --help)");
    }
    if (!known->takes_value) {
      known->set("");
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
    known->set(argv[++i]);
  }
  return true;
}

std::string CommandLine::settings() const {
  std::string text;
  for (const Flag& f : flags_) {
    if (!text.empty()) text += " ";
    text += f.name + " " + f.show();
  }
  return text;
}

Progress::Progress(std::string tool, int total)
    : tool_(std::move(tool)), total_(total), start_(std::chrono::steady_clock::now()) {}

void Progress::step(const std::string& what) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::cerr << tool_ << ": [" << ++done_ << "/" << total_ << "] " << what << " (" << std::fixed
            << std::setprecision(0) << seconds << " s)" << std::defaultfloat << std::endl;
}

JsonObject& JsonObject::add(const std::string& key, double value, int digits) {
  return addRaw(key, jsonNumber(value, digits));
}

JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& values, int digits) {
  std::string array = "[";
  for (size_t i = 0; i < values.size(); ++i) {
    array += (i ? ", " : "") + jsonNumber(values[i], digits);
  }
  return addRaw(key, array + "]");
}

JsonObject& JsonObject::add(const std::string& key, const JsonObject& object) {
  return addRaw(key, object.str());
}

JsonObject& JsonObject::addText(const std::string& key, const std::string& text) {
  return addRaw(key, quoted(text));
}

JsonObject& JsonObject::addRaw(const std::string& key, const std::string& json) {
  members_.emplace_back(key, json);
  return *this;
}

std::string JsonObject::str() const {
  std::string text = "{";
  for (size_t i = 0; i < members_.size(); ++i) {
    text += (i ? ", " : "") + quoted(members_[i].first) + ": " + members_[i].second;
  }
  return text + "}";
}

std::string jsonNumber(double value, int digits) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream text;
  text << std::setprecision(digits) << value;
  return text.str();
}

void checkFlag(const common::ParameterRange& range, double value, const std::string& unit) {
  if (value >= range.min && value <= range.max) return;
  std::ostringstream message;
  message << range.name << " " << value << " is outside [" << range.min << ", " << range.max << "]"
          << (unit.empty() ? "" : " " + unit);
  throw std::invalid_argument(message.str());
}

}  // namespace hdr_stereo::eval
