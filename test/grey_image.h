#pragma once

// Reads an 8-bit grey image for the tests: cv::imread (grey) or, in a build
// without OpenCV's imgcodecs (HDR_STEREO_TEST_PGM_IMAGES: the AArch64 cross
// build, since Debian's arm64 imgcodecs cannot be installed beside the amd64
// one), the binary PGM that scripts/check_aarch64 wrote from it with the
// host's imread (the same path, .pgm for .png), so both builds match the same
// pixels. Empty when the file is missing, as cv::imread.

#include <opencv2/core.hpp>

#include <string>

#ifdef HDR_STEREO_TEST_PGM_IMAGES
#include <fstream>
#include <limits>
#else
#include <opencv2/imgcodecs.hpp>
#endif

namespace hdr_stereo::test {

inline cv::Mat readGreyImage(const std::string& path) {
#ifdef HDR_STEREO_TEST_PGM_IMAGES
  const std::string pgm = path.substr(0, path.rfind('.')) + ".pgm";
  std::ifstream in(pgm, std::ios::binary);
  std::string magic;
  in >> magic;
  int size[3] = {0, 0, 0};  // width, height, maximum value
  for (int& value : size) {
    while (in >> std::ws && in.peek() == '#') {
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
    in >> value;
  }
  in.get();  // the one whitespace before the pixels
  if (!in || magic != "P5" || size[0] <= 0 || size[1] <= 0 || size[2] != 255) return cv::Mat();
  cv::Mat image(size[1], size[0], CV_8UC1);
  in.read(reinterpret_cast<char*>(image.data), static_cast<std::streamsize>(image.total()));
  return in ? image : cv::Mat();
#else
  return cv::imread(path, cv::IMREAD_GRAYSCALE);
#endif
}

}  // namespace hdr_stereo::test
