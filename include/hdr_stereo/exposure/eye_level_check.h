#pragma once

// Eyes apart told from the eyes' image levels, where the backend cannot
// report each eye's applied exposure (a dc1394 camera without embedded
// frame info, a simulator with its read-back withheld): the rule of
// exposure_transition.h where the read-back is missing
// (doc/exposure.md, "Exposure transitions").
//
// The measure: the log ratio of the two eyes' grey levels, the median over
// the deciles (10 % .. 90 %) of each eye's histogram that neither eye has
// clipped (1 < level < 254): the eyes see one scene, so at one exposure
// their deciles match up to the eyes' gain difference and the view's
// edges; a decile clipped in either eye says nothing. The decision: the
// ratio off the running median of the frames found in step by more than
// k MAD-sigmas of their spread (k = 3.29: a two-sided false-alarm rate of
// 1e-3 on a normal spread) and by more than k half grey levels at the
// level compared (the spread's floor: levels are whole grey levels). Where no decile is unclipped
// in both eyes, a decile black or white in one eye and not in the other bounds the ratio on one
// side, and a bound beyond the band decides. Until kMinInStep frames are in, the known bracket step
// decides: a ratio beyond half (in log) the exposure step between the frame's label and the one
// before it, the point halfway between one exposure and the other.

#include <deque>
#include <optional>

#include <opencv2/core.hpp>

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {

struct EyeLevelRatio {
  // log(left / right) at the deciles both eyes hold unclipped, if any.
  std::optional<double> log_ratio;
  double quantisation = 0.0;  // half a grey level at the level compared, in log
  // Bounds from the deciles one eye has clipped and the other not (a black
  // eye's level is at most 1.5, a white one's at least 253.5).
  std::optional<double> at_most, at_least;
};

// Nothing where no decile is unclipped in either eye (the frame is black or
// white in both: its levels cannot tell the eyes apart).
std::optional<EyeLevelRatio> eyeLevelRatio(const cv::Mat& left, const cv::Mat& right);

class EyeLevelCheck {
 public:
  // The false-alarm rate's k: the normal's two-sided 1e-3 quantile.
  static constexpr double kFalseAlarmSigmas = 3.29;
  static constexpr int kMinInStep = 10;    // frames in step before their spread decides
  static constexpr int kInStepKept = 100;  // the running window (4 s at 25 Hz)

  // Whether the eyes of a frame labelled `label_setting` (the scheduler's
  // label: the setting in force at it, if any) are apart by their levels.
  bool eyesApart(const cv::Mat& left, const cv::Mat& right,
                 const std::optional<double>& label_setting, const ExposureSpace& space);

  int framesDecided() const { return decided_; }
  int framesUndecided() const { return undecided_; }  // black or white in both eyes

 private:
  std::deque<double> in_step_;  // log ratios of the frames found in step
  std::optional<double> previous_label_;
  int decided_ = 0;
  int undecided_ = 0;
};

}  // namespace hdr_stereo::exposure
