// eyes_apart_study: why stereo_node drops a pair whose eyes were exposed apart
// rather than matching it with the eyes' levels made alike. On corner_lamp
// (realistic camera, lamp on, the transition effects off so that each eye is
// where it is told), the left eye at each of the five bracket settings and the
// right eye at the same setting (steady) or one bracket step away, matched
// raw and after matching the right eye's histogram to the left's (what a
// pipeline can do without knowing the response curve). Prints valid
// disparities and the share more than 2 px from the truth.
//   eyes_apart_study
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/disparity_quality.h"
using namespace hdr_stereo;

namespace {

cv::Mat grabAt(camera::SimStereoCamera& c, const camera::Exposure& e, bool right, cv::Mat* truth) {
  c.commandExposure(e);
  camera::StereoFrame f;
  std::string err;
  for (int i = 0; i < 8; ++i) c.grab(&f, &err);
  if (truth) *truth = c.groundTruthDisparity().clone();
  return right ? f.right : f.left;
}
cv::Mat histMatch(const cv::Mat& src, const cv::Mat& ref) {
  int hs[256] = {0}, hr[256] = {0};
  for (int i = 0; i < (int)src.total(); ++i) {
    hs[src.data[i]]++;
    hr[ref.data[i]]++;
  }
  double cs[256], cr[256];
  double a = 0, b = 0;
  for (int i = 0; i < 256; ++i) {
    a += hs[i];
    b += hr[i];
    cs[i] = a / src.total();
    cr[i] = b / ref.total();
  }
  cv::Mat lut(1, 256, CV_8U);
  int j = 0;
  for (int i = 0; i < 256; ++i) {
    while (j < 255 && cr[j] < cs[i]) ++j;
    lut.at<uchar>(i) = j;
  }
  cv::Mat out;
  cv::LUT(src, lut, out);
  return out;
}
}  // namespace

int main() {
  camera::SimStereoCameraOptions o;
  camera::applySimCameraPreset(camera::SimCameraPreset::kRealistic, &o);
  o.gain_lag_frames = 0;
  o.command_jitter_probability = 0;
  o.eye_lag_probability = 0;
  camera::SimStereoCamera cam(sim::shippedScenesDirectory() + "/corner_lamp.yaml", o);
  exposure::ExposureSpace space(cam.exposureRange(), cam.framePeriod());
  stereo::BlockMatcher m;
  const double settings[] = {0, 25, 50, 75, 100};
  printf("E_left E_right | steady valid bad2 | raw valid bad2 | hist valid bad2\n");
  for (int i = 0; i < 5; ++i)
    for (int d : {-1, 1}) {
      if (i + d < 0 || i + d > 4) continue;
      cv::Mat truth;
      cv::Mat l = grabAt(cam, space.toExposure(settings[i]), false, &truth);
      cv::Mat r_same = grabAt(cam, space.toExposure(settings[i]), true, nullptr);
      cv::Mat r_other = grabAt(cam, space.toExposure(settings[i + d]), true, nullptr);
      auto q = [&](const cv::Mat& r) {
        return stereo::evaluateDisparity(m.compute(l, r).disparity, truth);
      };
      auto s = q(r_same), raw = q(r_other), hm = q(histMatch(r_other, l));
      printf("%5.0f %5.0f | %7d %5.2f%% | %7d %5.2f%% | %7d %5.2f%%\n", settings[i],
             settings[i + d], s.valid, 100 * s.bad_rate(), raw.valid, 100 * raw.bad_rate(),
             hm.valid, 100 * hm.bad_rate());
    }
}
