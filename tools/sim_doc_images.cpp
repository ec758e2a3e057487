// sim_doc_images: the README's pictures of the simulator, written to
// <out_dir> (default doc/images): per shipped scene, the left image halfway
// along its trajectory at the single exposure that leaves most pixels neither
// dark nor saturated; a five-exposure bracket strip of corner_lamp (lamp on);
// and a bracket strip of the relit Middlebury Art pair.
//   sim_doc_images [out_dir] [middlebury_dir]
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/sim/image_scene.h"
#include "hdr_stereo/sim/scene_file.h"

namespace {

using hdr_stereo::camera::Exposure;
using hdr_stereo::camera::ExposureRange;

// Exposure at f in [0, 1] of the range, log-spaced in shutter x gain.
Exposure exposureAt(const ExposureRange& range, double f) {
  const double gain_span = std::pow(10.0, (range.gain_max_db - range.gain_min_db) / 20.0);
  const double shutter_span = range.shutter_max_s / range.shutter_min_s;
  const double product = std::pow(shutter_span * gain_span, f);
  if (product <= shutter_span) return {range.shutter_min_s * product, range.gain_min_db};
  return {range.shutter_max_s, range.gain_min_db + 20.0 * std::log10(product / shutter_span)};
}

double wellExposedFraction(const cv::Mat& image) {
  return cv::countNonZero((image > 5) & (image < 250)) / static_cast<double>(image.total());
}

cv::Mat half(const cv::Mat& image) {
  cv::Mat small;
  cv::resize(image, small, cv::Size(image.cols / 2, image.rows / 2), 0, 0, cv::INTER_AREA);
  return small;
}

bool write(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    std::cerr << "cannot write " << path << "\n";
    return false;
  }
  std::cout << "wrote " << path << "\n";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const char* const usage =
      "usage: sim_doc_images [out_dir] [middlebury_dir]\n"
      "  out_dir (default doc/images), middlebury_dir holding Art/view1.png\n"
      "  (default ../shared/data/middlebury)\n";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << usage;
      return 0;
    }
    if (!arg.empty() && arg[0] == '-') {
      std::cerr << "sim_doc_images: unknown option " << arg << "\n" << usage;
      return 2;
    }
  }
  if (argc > 3) {
    std::cerr << "sim_doc_images: at most two arguments\n" << usage;
    return 2;
  }
  const std::string out = argc > 1 ? argv[1] : "doc/images";
  const std::string middlebury = argc > 2 ? argv[2] : "../shared/data/middlebury";
  if (cv::imread(middlebury + "/Art/view1.png").empty()) {
    std::cerr << "sim_doc_images: no " << middlebury << "/Art/view1.png (middlebury_dir)\n"
              << usage;
    return 2;
  }
  const std::string scenes = hdr_stereo::sim::shippedScenesDirectory();
  const std::vector<std::string> names = {
      "corner_lamp",           "shed_drive",        "shadow_obstacle", "loading_dock",
      "indoor_outdoor_indoor", "industrial_street", "underpass"};
  std::string error;
  for (const auto& name : names) {
    hdr_stereo::camera::SimStereoCameraOptions options;
    options.response_delay_s = 0.0;
    auto camera =
        hdr_stereo::camera::SimStereoCamera::create(scenes + "/" + name + ".yaml", options, &error);
    if (!camera) {
      std::cerr << error << "\n";
      return 1;
    }
    const double duration = camera->trajectoryDuration();
    camera->skipFrames(static_cast<uint64_t>(0.5 * duration / camera->framePeriod()));
    hdr_stereo::camera::StereoFrame frame;
    if (!camera->grab(&frame, &error)) {
      std::cerr << error << "\n";
      return 1;
    }
    // Candidate exposures of the same scene luminance, through the camera's sensor.
    cv::Mat1b best;
    double best_fraction = -1.0;
    for (int i = 0; i <= 40; ++i) {
      const Exposure e = exposureAt(camera->exposureRange(), i / 40.0);
      cv::Mat1b image;
      camera->sensor().expose(camera->leftLuminance(), e.shutter_s, e.gain_db, 0, &image);
      const double fraction = wellExposedFraction(image);
      if (fraction > best_fraction) {
        best_fraction = fraction;
        best = image;
      }
    }
    if (!write(out + "/sim_" + name + ".png", half(best))) return 1;
  }

  // corner_lamp bracket: five exposures spread over the range, lamp on.
  {
    hdr_stereo::camera::SimStereoCameraOptions options;
    options.response_delay_s = 0.0;
    hdr_stereo::camera::SimStereoCamera camera(scenes + "/corner_lamp.yaml", options);
    std::vector<cv::Mat> tiles;
    for (int i = 0; i < 5; ++i) {
      camera.commandExposure(exposureAt(camera.exposureRange(), i / 4.0));
      hdr_stereo::camera::StereoFrame frame;
      if (!camera.grab(&frame, &error)) return 1;
      tiles.push_back(half(half(frame.left)));
    }
    cv::Mat strip;
    cv::hconcat(tiles, strip);
    if (!write(out + "/sim_corner_lamp_bracket.png", strip)) return 1;
  }

  // Middlebury Art, relit at 1000:1 and bracketed.
  try {
    const auto scene = hdr_stereo::sim::ImageScene::load(middlebury + "/Art");
    const hdr_stereo::sim::SensorModel sensor;
    std::vector<cv::Mat> tiles;
    hdr_stereo::camera::ExposureRange range{20e-6, 0.04, 0.0, 12.0, 1, 4095, 0, 4095};
    for (int i = 0; i < 4; ++i) {
      const Exposure e = exposureAt(range, i / 3.0);
      cv::Mat1b left, right;
      scene.expose(sensor, e.shutter_s, e.gain_db, 0, &left, &right);
      tiles.push_back(half(left));
    }
    cv::Mat strip;
    cv::hconcat(tiles, strip);
    if (!write(out + "/sim_middlebury_art_bracket.png", strip)) return 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
