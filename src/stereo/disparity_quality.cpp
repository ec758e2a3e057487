#include "hdr_stereo/stereo/disparity_quality.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hdr_stereo::stereo {

DisparityQuality evaluateDisparity(const cv::Mat& disparity, const cv::Mat& truth,
                                   double bad_threshold_px) {
  if (disparity.type() != CV_32FC1 || truth.type() != CV_32FC1 ||
      disparity.size() != truth.size()) {
    throw std::invalid_argument("evaluateDisparity: need CV_32FC1 images of one size");
  }
  DisparityQuality quality;
  quality.total = static_cast<int>(disparity.total());
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* t = truth.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if (std::isnan(d[x])) continue;
      ++quality.valid;
      if (!(t[x] > 0.0f)) continue;
      ++quality.valid_known;
      if (std::abs(d[x] - t[x]) > bad_threshold_px) ++quality.bad;
    }
  }
  return quality;
}

cv::Mat stereoBmDisparity(const cv::Mat& left, const cv::Mat& right, const MatcherParams& params) {
  cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(params.num_disparities, params.window_size);
  bm->setPreFilterType(params.prefilter == Prefilter::kXSobel
                           ? cv::StereoBM::PREFILTER_XSOBEL
                           : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
  bm->setPreFilterSize(params.prefilter_size);
  bm->setPreFilterCap(params.prefilter_cap);
  bm->setMinDisparity(params.min_disparity);
  bm->setTextureThreshold(static_cast<int>(params.texture_threshold));
  bm->setUniquenessRatio(static_cast<int>(params.uniqueness_ratio));
  bm->setSpeckleWindowSize(params.speckle_size);
  bm->setSpeckleRange(static_cast<int>(std::lround(16.0 * params.speckle_range)));
  cv::Mat fixed_point;
  bm->compute(left, right, fixed_point);
  cv::Mat disparity(fixed_point.size(), CV_32FC1);
  const int invalid_below = 16 * params.min_disparity;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < fixed_point.rows; ++y) {
    const int16_t* in = fixed_point.ptr<int16_t>(y);
    float* out = disparity.ptr<float>(y);
    for (int x = 0; x < fixed_point.cols; ++x) {
      out[x] = in[x] < invalid_below ? nan : in[x] / 16.0f;
    }
  }
  return disparity;
}

cv::Mat readMiddleburyTruth(const std::string& path, double scale) {
  const cv::Mat stored = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (stored.empty()) throw std::invalid_argument("cannot read ground truth " + path);
  cv::Mat truth;
  stored.convertTo(truth, CV_32FC1, 1.0 / scale);
  return truth;
}

}  // namespace hdr_stereo::stereo
