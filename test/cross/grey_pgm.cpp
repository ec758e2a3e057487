// Host helper of scripts/check_aarch64: each PNG named on the command line as
// the binary PGM beside it in the output folder, read with the host's
// cv::imread (grey), which the AArch64 test build cannot link (test/grey_image.h).
//   grey_pgm OUT_DIR IN_ROOT FILE.png...   (OUT_DIR/<FILE relative to IN_ROOT>.pgm)
#include <opencv2/imgcodecs.hpp>

#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: grey_pgm OUT_DIR IN_ROOT FILE.png...\n";
    return 2;
  }
  const std::string out_dir = argv[1], root = argv[2];
  for (int i = 3; i < argc; ++i) {
    const std::string in = argv[i];
    const cv::Mat grey = cv::imread(in, cv::IMREAD_GRAYSCALE);
    if (grey.empty() || in.compare(0, root.size(), root) != 0) {
      std::cerr << "grey_pgm: cannot read " << in << " (under " << root << ")\n";
      return 1;
    }
    const std::string relative = in.substr(root.size());
    const std::string out = out_dir + relative.substr(0, relative.rfind('.')) + ".pgm";
    if (!cv::imwrite(out, grey)) {
      std::cerr << "grey_pgm: cannot write " << out << "\n";
      return 1;
    }
  }
  return 0;
}
