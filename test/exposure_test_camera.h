#pragma once

// What the exposure scheduler's tests share: a 25 Hz frame clock, a camera that
// takes commands after its response delay (and may lose some), and the 1-D
// two-region scene the adaptive probe is tested on.

#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include <opencv2/core.hpp>

#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::exposure::test {

constexpr double kFramePeriod = 0.04;  // 25 Hz
constexpr double kSpanDb = 78.0;

inline double stampOf(int k) {
  return k * kFramePeriod;
}

// A camera that applies a command from the first frame at least its response
// delay after the frame it was issued after, as SimStereoCamera does. It
// ignores the commands numbered in `ignored` (1: the first), keeping what it had.
class DelayedCamera {
 public:
  // `initial`: the setting it exposes at before any command (none: unknown).
  explicit DelayedCamera(double delay_s, std::set<int> ignored = {},
                         std::optional<double> initial = std::nullopt)
      : delay_s_(delay_s), ignored_(std::move(ignored)) {
    if (initial) commands_[-1e9] = *initial;
  }
  void command(double issued_after_stamp, double setting) {
    if (ignored_.count(++sent_)) return;
    commands_[issued_after_stamp + delay_s_] = setting;
  }
  std::optional<double> effectiveAt(double stamp) const {
    std::optional<double> value;
    for (const auto& [from, setting] : commands_) {
      if (from <= stamp + 1e-9) value = setting;
    }
    return value;
  }

 private:
  double delay_s_;
  std::set<int> ignored_;
  int sent_ = 0;
  std::map<double, double> commands_;
};

// A 1-D scene of 100 pixels: pixel p is valid at setting e when e lies within
// 20 of its best setting, 20 for the first half (lit) and 80 for the second
// (shadowed); `shift` moves the lit half's best setting (the lamp changing).
inline stereo::ValidMask sceneMask(double e, double shift = 0.0) {
  stereo::DisparityImage image;
  image.disparity = cv::Mat(1, 100, CV_32FC1, cv::Scalar(std::nanf("")));
  for (int p = 0; p < 100; ++p) {
    const double best = p < 50 ? 20.0 + shift : 80.0;
    if (std::abs(e - best) < 20.0) image.disparity.at<float>(0, p) = 1.0f;
  }
  return stereo::validMaskOf(image);
}

}  // namespace hdr_stereo::exposure::test
