#pragma once

// The experiments' camera: one simulated stereo camera with the exposure space,
// the exposure scheduler and the matcher that the nodes use, stepped frame by
// frame without ROS (every frame is matched, so results do not depend on the
// machine's speed).

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "hdr_stereo/exposure/exposure_space.h"
#include "hdr_stereo/exposure/exposure_transition.h"
#include "hdr_stereo/sim/scene.h"
#include "hdr_stereo/stereo/block_matcher.h"

namespace hdr_stereo::eval {

struct RigOptions {
  std::string scene;  // shipped scene name or file
  // Simulated camera preset (sim_camera_preset.h): "realistic" or "ideal".
  std::string camera = "realistic";
  // Effects of the preset taken back (camera::simCameraEffects()), e.g. {"glare"}.
  std::vector<std::string> without;
  uint64_t seed = 1;  // the camera's noise (SimStereoCameraOptions::seed)
  int width = 640;
  int height = 480;
  std::map<std::string, std::vector<sim::LampInterval>> lamp_schedules;
  exposure::SchedulerConfig scheduler;
  // false: the camera withholds each eye's exposure
  // (SimStereoCameraOptions::report_exposure); the eyes' levels tell them apart.
  bool report_exposure = true;
};

class ExperimentRig {
 public:
  explicit ExperimentRig(const RigOptions& options);

  camera::SimStereoCamera& camera() { return *camera_; }
  const exposure::ExposureSpace& space() const { return *space_; }
  exposure::ExposureScheduler& scheduler() { return *scheduler_; }

  void command(double setting);
  camera::StereoFrame grab();
  // The first frame really taken at `setting` (waits out the response delay).
  camera::StereoFrame grabSettled(double setting);
  // One frame under the scheduler: grabs, then commands what the scheduler plans.
  camera::StereoFrame step();
  // The scheduler's label of the frame the last step() grabbed (role, cycle index).
  const exposure::FrameLabel& lastLabel() const { return last_label_; }
  // What its eyes were exposed at: a frame mid-transition is labelled not
  // merged, and one with its eyes apart is not to be matched
  // (exposure_transition.h), as stereo_node does with camera_node's frames.
  const exposure::FrameExposure& lastExposure() const { return last_exposure_; }
  stereo::DisparityImage match(const camera::StereoFrame& frame);
  const stereo::MatcherParams& matcherParams() const { return matcher_.params(); }
  // Matches `frame` and gives its N to the scheduler (the limit prober needs it).
  stereo::DisparityImage matchAndReport(const camera::StereoFrame& frame);

 private:
  std::unique_ptr<camera::SimStereoCamera> camera_;
  std::unique_ptr<exposure::ExposureSpace> space_;
  std::unique_ptr<exposure::ExposureScheduler> scheduler_;
  stereo::BlockMatcher matcher_;
  exposure::FrameLabel last_label_;
  exposure::FrameExposure last_exposure_;
  exposure::EyeLevelCheck levels_;  // where the camera withholds the eyes' exposures
};

// Creates `path` and its parents; throws std::runtime_error when it cannot.
void createOutputDirectory(const std::string& path);

// A comma-separated command-line list ("a,b,,c"), empty entries skipped.
std::vector<std::string> splitList(const std::string& text);
// The other way: "a,b,c".
std::string joinList(const std::vector<std::string>& parts);

// The exposure techniques the experiments compare, by the names their reports
// and JSON use: auto, the best fixed exposure (for the dark and the lit scene,
// or one for a drive), the paper's cycle with limit probing (`limits: paper`),
// the plain bracket over the full range (`limits: full`) and the cycle with
// coverage-chosen settings and dead-time-free probes (`limits: adaptive`).
enum class ExposureTechnique {
  kAuto,
  kFixedDark,
  kFixedLit,
  kFixed,
  kPaper,
  kFullBracket,
  kAdaptive
};
inline constexpr std::array kTechniqueNames{
    common::EnumName<ExposureTechnique>{ExposureTechnique::kAuto, "auto"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kFixedDark, "fixed_dark"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kFixedLit, "fixed_lit"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kFixed, "fixed"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kPaper, "paper"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kFullBracket, "full_bracket"},
    common::EnumName<ExposureTechnique>{ExposureTechnique::kAdaptive, "adaptive"},
};
// Comma-separated names; throws std::invalid_argument naming an unknown one.
std::vector<ExposureTechnique> parseTechniques(const std::string& list);
std::string techniqueName(ExposureTechnique technique);
// The names, comma-separated (what parseTechniques reads).
std::string techniqueNames(const std::vector<ExposureTechnique>& techniques);
// The scheduler configuration of a technique (fixed ones at `fixed_setting`).
exposure::SchedulerConfig schedulerFor(ExposureTechnique technique, double fixed_setting);

// Auto exposure's targets an experiment sweeps (--auto-targets "0.18,0.3"):
// each within the scheduler's auto_target range, distinct; throws
// std::invalid_argument naming the value and the range.
std::vector<double> parseAutoTargets(const std::string& list);
std::string autoTargetNames(const std::vector<double>& targets);
// The sweep the paper's tables report auto's best over: from a grey card's
// reflectance (0.18, the scheduler's default) to mid-grey output (0.5).
inline const char kAutoTargetSweep[] = "0.18,0.3,0.4,0.5";
// --auto-metering: average or centre_weighted; throws std::invalid_argument otherwise.
exposure::Metering parseAutoMetering(const std::string& name);

// `count` settings evenly over the full exposure range [0, 100].
std::vector<double> evenSettings(int count);

}  // namespace hdr_stereo::eval
