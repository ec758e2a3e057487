#include "hdr_stereo/exposure/eye_level_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace hdr_stereo::exposure {

namespace {

constexpr int kDeciles = 9;

// Each decile's grey level (10 % .. 90 % of the pixels at or below it).
std::array<int, kDeciles> deciles(const cv::Mat& image) {
  std::array<uint64_t, 256> histogram{};
  for (int r = 0; r < image.rows; ++r) {
    const uint8_t* row = image.ptr<uint8_t>(r);
    for (int c = 0; c < image.cols; ++c) ++histogram[row[c]];
  }
  const uint64_t total = static_cast<uint64_t>(image.rows) * image.cols;
  std::array<int, kDeciles> levels{};
  uint64_t below = 0;
  int d = 0;
  for (int v = 0; v < 256 && d < kDeciles; ++v) {
    below += histogram[v];
    while (d < kDeciles && below * 10 >= total * static_cast<uint64_t>(d + 1)) levels[d++] = v;
  }
  return levels;
}

double median(std::vector<double> values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (values.size() % 2 == 1) return values[mid];
  const double upper = values[mid];
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + mid));
}

}  // namespace

std::optional<EyeLevelRatio> eyeLevelRatio(const cv::Mat& left, const cv::Mat& right) {
  if (left.empty() || right.empty() || left.type() != CV_8UC1 || right.type() != CV_8UC1) {
    return std::nullopt;
  }
  const auto l = deciles(left), r = deciles(right);
  EyeLevelRatio out;
  std::vector<double> ratios;
  int lowest = 255;
  const auto clippedLow = [](int v) { return v <= 1; };
  const auto clippedHigh = [](int v) { return v >= 254; };
  for (int d = 0; d < kDeciles; ++d) {
    const bool l_in = !clippedLow(l[d]) && !clippedHigh(l[d]);
    const bool r_in = !clippedLow(r[d]) && !clippedHigh(r[d]);
    if (l_in && r_in) {
      ratios.push_back(std::log(static_cast<double>(l[d]) / r[d]));
      lowest = std::min({lowest, l[d], r[d]});
      continue;
    }
    // One eye clipped: its level is at most 1.5 (black) or at least 253.5
    // (white), which bounds the ratio on one side.
    if (l_in == r_in) continue;
    const int clipped = l_in ? r[d] : l[d];
    // The unclipped eye's level half a grey level towards the clipped one's.
    const double unclipped = (l_in ? l[d] : r[d]) + (clippedLow(clipped) ? -0.5 : 0.5);
    const double bound = std::log((clippedLow(clipped) ? 1.5 : 253.5) / unclipped);
    // log(left / right) with the clipped eye's bound in its place.
    const double log_ratio = l_in ? -bound : bound;
    const bool at_most = clippedLow(clipped) != l_in;  // left black, or right white
    if (at_most) {
      out.at_most = std::min(out.at_most.value_or(log_ratio), log_ratio);
    } else {
      out.at_least = std::max(out.at_least.value_or(log_ratio), log_ratio);
    }
  }
  if (ratios.empty() && !out.at_most && !out.at_least) return std::nullopt;
  if (!ratios.empty()) {
    out.log_ratio = median(ratios);
    out.quantisation = std::log1p(0.5 / lowest);
  }
  return out;
}

bool EyeLevelCheck::eyesApart(const cv::Mat& left, const cv::Mat& right,
                              const std::optional<double>& label_setting,
                              const ExposureSpace& space) {
  const std::optional<double> previous = previous_label_;
  previous_label_ = label_setting;
  const auto ratio = eyeLevelRatio(left, right);
  if (!ratio) {
    ++undecided_;
    return false;
  }
  ++decided_;
  // The band of ratios the eyes in step show at this setting.
  std::optional<double> centre, half_width;
  if (static_cast<int>(in_step_.size()) >= kMinInStep) {
    const std::vector<double> samples(in_step_.begin(), in_step_.end());
    centre = median(samples);
    std::vector<double> deviations;
    for (const double value : samples) deviations.push_back(std::abs(value - *centre));
    half_width = kFalseAlarmSigmas * 1.4826 * median(deviations);
  }
  if (!centre || !half_width) {
    // The eyes can be split between this label's exposure and the one before.
    // Before any label, or the first after none: anything off by more than
    // the levels' quantisation.
    if (!label_setting || !previous) {
      centre = 0.0;
      half_width = 0.0;
    } else {
      centre = 0.0;
      half_width =
          0.5 * std::abs(std::log(camera::linearExposure(space.toExposure(*label_setting)) /
                                  camera::linearExposure(space.toExposure(*previous))));
    }
  }
  bool apart = false;
  if (half_width) {
    const double band = std::max(*half_width, kFalseAlarmSigmas * ratio->quantisation);
    if (ratio->log_ratio) {
      apart = std::abs(*ratio->log_ratio - *centre) > band;
    } else {
      apart = (ratio->at_most && *ratio->at_most < *centre - band) ||
              (ratio->at_least && *ratio->at_least > *centre + band);
    }
  }
  if (!apart && ratio->log_ratio) {
    in_step_.push_back(*ratio->log_ratio);
    if (static_cast<int>(in_step_.size()) > kInStepKept) in_step_.pop_front();
  }
  return apart;
}

}  // namespace hdr_stereo::exposure
