// sim_snapshot: writes the left (and right) image of a scene at a given
// exposure and scene time, for looking at scenes while writing them.
//   sim_snapshot <scene.yaml> <out_prefix> [shutter_s] [gain_db] [time_s]
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <iostream>

#include "hdr_stereo/camera/sim_stereo_camera.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: sim_snapshot <scene.yaml> <out_prefix> [shutter_s] [gain_db] [time_s]\n";
    return 2;
  }
  hdr_stereo::camera::SimStereoCameraOptions options;
  options.response_delay_s = 0.0;
  options.initial_exposure.shutter_s = argc > 3 ? std::atof(argv[3]) : 0.005;
  options.initial_exposure.gain_db = argc > 4 ? std::atof(argv[4]) : 0.0;
  const double time_s = argc > 5 ? std::atof(argv[5]) : 0.0;
  std::string error;
  auto camera = hdr_stereo::camera::SimStereoCamera::create(argv[1], options, &error);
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
  const std::string prefix = argv[2];
  cv::imwrite(prefix + "_left.png", frame.left);
  cv::imwrite(prefix + "_right.png", frame.right);
  std::cout << "t=" << frame.stamp_s << " s, shutter " << frame.true_exposure->shutter_s
            << " s, gain " << frame.true_exposure->gain_db << " dB\n";
  return 0;
}
