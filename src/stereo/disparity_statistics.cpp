#include "hdr_stereo/stereo/disparity_statistics.h"

#include <cmath>
#include <stdexcept>

namespace hdr_stereo::stereo {

DisparityStatistics computeStatistics(const DisparityImage& image, double processing_time_s) {
  if (image.disparity.type() != CV_32FC1 || image.confidence.type() != CV_32FC1 ||
      image.disparity.size() != image.confidence.size()) {
    throw std::invalid_argument(
        "disparity statistics: need CV_32FC1 disparity and confidence of one size");
  }
  DisparityStatistics stats;
  stats.processing_time_s = processing_time_s;
  stats.total_count = static_cast<uint32_t>(image.disparity.total());
  double confidence_sum = 0.0;
  double valid_confidence_sum = 0.0;
  for (int y = 0; y < image.disparity.rows; ++y) {
    const float* d = image.disparity.ptr<float>(y);
    const float* c = image.confidence.ptr<float>(y);
    for (int x = 0; x < image.disparity.cols; ++x) {
      confidence_sum += c[x];
      if (!std::isnan(d[x])) {
        ++stats.valid_count;
        valid_confidence_sum += c[x];
      }
    }
  }
  if (stats.total_count > 0) {
    stats.valid_fraction = static_cast<double>(stats.valid_count) / stats.total_count;
    stats.mean_confidence = confidence_sum / stats.total_count;
  }
  if (stats.valid_count > 0) stats.mean_valid_confidence = valid_confidence_sum / stats.valid_count;
  return stats;
}

}  // namespace hdr_stereo::stereo
