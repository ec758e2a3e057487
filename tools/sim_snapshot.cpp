// sim_snapshot: writes the left (and right) image of a scene at a given
// exposure and scene time, for looking at scenes while writing them.
//   sim_snapshot [--camera realistic|ideal] <scene.yaml> <out_prefix> [shutter_s] [gain_db]
//                [time_s]
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string preset = "realistic";
  if (args.size() >= 2 && args[0] == "--camera") {
    preset = args[1];
    args.erase(args.begin(), args.begin() + 2);
  }
  if (args.size() < 2) {
    std::cerr << "usage: sim_snapshot [--camera realistic|ideal] <scene.yaml> <out_prefix> "
                 "[shutter_s] [gain_db] [time_s]\n";
    return 2;
  }
  hdr_stereo::camera::SimStereoCameraOptions options;
  try {
    hdr_stereo::camera::applySimCameraPreset(hdr_stereo::camera::parseSimCameraPreset(preset),
                                             &options);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  options.response_delay_s = 0.0;
  options.initial_exposure.shutter_s = args.size() > 2 ? std::atof(args[2].c_str()) : 0.005;
  options.initial_exposure.gain_db = args.size() > 3 ? std::atof(args[3].c_str()) : 0.0;
  const double time_s = args.size() > 4 ? std::atof(args[4].c_str()) : 0.0;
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
