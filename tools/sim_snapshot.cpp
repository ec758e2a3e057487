// sim_snapshot: writes the left (and right) image of a scene at a given
// exposure and scene time, for looking at scenes while writing them.
//   sim_snapshot [--camera realistic|ideal] <scene.yaml> <out_prefix> [shutter_s] [gain_db]
//                [time_s]
#include <opencv2/imgcodecs.hpp>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"

namespace {

const char* const kUsage =
    "usage: sim_snapshot [--camera realistic|ideal] <scene.yaml> <out_prefix> [shutter_s] "
    "[gain_db] [time_s]\n"
    "  shutter_s > 0 (default 0.005), gain_db (default 0), time_s >= 0 of scene time (default 0)\n";

// `text` as a whole number, else std::invalid_argument naming `name`.
double number(const char* name, const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(name) + " = '" + text + "' is not a number");
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "-h" || args[0] == "--help")) {
    std::cout << kUsage;
    return 0;
  }
  std::string preset = "realistic";
  if (args.size() >= 2 && args[0] == "--camera") {
    preset = args[1];
    args.erase(args.begin(), args.begin() + 2);
  }
  hdr_stereo::camera::SimStereoCameraOptions options;
  double time_s = 0.0;
  try {
    for (const auto& arg : args) {
      if (!arg.empty() && arg[0] == '-' && arg.size() > 1 && !std::isdigit(arg[1])) {
        throw std::invalid_argument("unknown option " + arg);
      }
    }
    if (args.size() < 2 || args.size() > 5) {
      throw std::invalid_argument("needs a scene and an output prefix, and at most three numbers");
    }
    hdr_stereo::camera::applySimCameraPreset(hdr_stereo::camera::parseSimCameraPreset(preset),
                                             &options);
    options.initial_exposure.shutter_s = args.size() > 2 ? number("shutter_s", args[2]) : 0.005;
    options.initial_exposure.gain_db = args.size() > 3 ? number("gain_db", args[3]) : 0.0;
    time_s = args.size() > 4 ? number("time_s", args[4]) : 0.0;
    if (!(options.initial_exposure.shutter_s > 0.0)) {
      throw std::invalid_argument("shutter_s = " + args[2] + " must be > 0 s");
    }
    if (time_s < 0.0) throw std::invalid_argument("time_s = " + args[4] + " must be >= 0 s");
  } catch (const std::exception& e) {
    std::cerr << "sim_snapshot: " << e.what() << "\n" << kUsage;
    return 2;
  }
  options.response_delay_s = 0.0;
  std::string error;
  auto camera = hdr_stereo::camera::SimStereoCamera::create(args[0], options, &error);
  if (!camera) {
    std::cerr << error << "\n";
    return 1;
  }
  hdr_stereo::camera::StereoFrame frame;
  while (camera->nextFrameTime() < time_s - 1e-9) {
    if (!camera->grab(&frame, &error)) break;
  }
  if (!camera->grab(&frame, &error)) {
    std::cerr << error << "\n";
    return 1;
  }
  const std::string prefix = args[1];
  cv::imwrite(prefix + "_left.png", frame.left);
  cv::imwrite(prefix + "_right.png", frame.right);
  std::cout << "t=" << frame.stamp_s << " s, shutter " << frame.true_exposure->shutter_s
            << " s, gain " << frame.true_exposure->gain_db << " dB (" << preset << " camera)\n";
  return 0;
}
