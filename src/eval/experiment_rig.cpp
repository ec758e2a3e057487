#include "hdr_stereo/eval/experiment_rig.h"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/exposure/exposure_transition.h"
#include "hdr_stereo/exposure/metering.h"
#include "hdr_stereo/exposure/scheduler_ranges.h"
#include "hdr_stereo/sim/scene_file.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo::eval {

ExperimentRig::ExperimentRig(const RigOptions& options) {
  camera::SimStereoCameraOptions sim;
  camera::applySimCameraPreset(camera::parseSimCameraPreset(options.camera), &sim);
  for (const auto& effect : options.without) camera::withoutSimCameraEffect(effect, &sim);
  sim.seed = options.seed;
  sim.width = options.width;
  sim.height = options.height;
  sim.lamp_schedules = options.lamp_schedules;
  sim.report_exposure = options.report_exposure;
  camera_ = std::make_unique<camera::SimStereoCamera>(sim::resolveScenePath(options.scene), sim);
  space_ =
      std::make_unique<exposure::ExposureSpace>(camera_->exposureRange(), camera_->framePeriod());
  scheduler_ = std::make_unique<exposure::ExposureScheduler>(
      options.scheduler, camera_->framePeriod(), space_->spanDb());
  if (options.scheduler.mode == exposure::ExposureMode::kFixed) {
    command(options.scheduler.fixed_setting);
  }
}

void ExperimentRig::command(double setting) {
  camera_->commandExposure(space_->toExposure(setting));
}

camera::StereoFrame ExperimentRig::grab() {
  camera::StereoFrame frame;
  std::string error;
  if (!camera_->grab(&frame, &error)) throw std::runtime_error(error);
  return frame;
}

camera::StereoFrame ExperimentRig::grabSettled(double setting) {
  command(setting);
  const camera::Exposure wanted = space_->toExposure(setting);
  for (int i = 0; i < 100; ++i) {
    auto frame = grab();
    // Both eyes, shutter and gain: the eyes and the features settle apart.
    const auto at = [&](const std::optional<camera::Exposure>& e) {
      return e && std::abs(e->shutter_s - wanted.shutter_s) <= 1e-9 &&
             std::abs(e->gain_db - wanted.gain_db) <= 1e-9;
    };
    if (at(frame.true_exposure) && at(frame.true_exposure_right)) return frame;
  }
  throw std::runtime_error("exposure command never took effect");
}

camera::StereoFrame ExperimentRig::step() {
  auto frame = grab();
  const cv::Mat& left = frame.left;
  auto plan = scheduler_->onFrame(frame.stamp_s,
                                  exposure::meteredLevel(left.data, left.cols, left.rows, left.step,
                                                         scheduler_->config().auto_metering));
  // Labelled by what the eyes were exposed at, as camera_node labels them.
  last_exposure_ = exposure::labelByFrameExposure(frame, *space_, true, scheduler_.get(), &plan,
                                                  nullptr, &levels_);
  last_label_ = plan.frame;
  if (plan.command) command(*plan.command);
  return frame;
}

stereo::DisparityImage ExperimentRig::match(const camera::StereoFrame& frame) {
  return matcher_.compute(frame.left, frame.right);
}

stereo::DisparityImage ExperimentRig::matchAndReport(const camera::StereoFrame& frame) {
  auto disparity = match(frame);
  const stereo::ValidMask mask = stereo::validMaskOf(disparity);
  scheduler_->onValidity(frame.stamp_s, mask.count(), &mask);
  return disparity;
}

void createOutputDirectory(const std::string& path) {
  // std::filesystem needs -lstdc++fs on Noetic's GCC 9; mkdir -p is everywhere.
  if (std::system(("mkdir -p '" + path + "'").c_str()) != 0) {
    throw std::runtime_error("cannot create directory " + path);
  }
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

std::string joinList(const std::vector<std::string>& parts) {
  std::string text;
  for (const auto& part : parts) text += (text.empty() ? "" : ",") + part;
  return text;
}

std::vector<ExposureTechnique> parseTechniques(const std::string& list) {
  std::vector<ExposureTechnique> techniques;
  for (const std::string& name : splitList(list)) {
    techniques.push_back(common::parseEnum(kTechniqueNames, "exposure technique", name));
  }
  return techniques;
}

std::string techniqueName(ExposureTechnique technique) {
  return common::enumName(kTechniqueNames, technique);
}

std::string techniqueNames(const std::vector<ExposureTechnique>& techniques) {
  std::vector<std::string> names;
  for (const auto technique : techniques) names.push_back(techniqueName(technique));
  return joinList(names);
}

exposure::SchedulerConfig schedulerFor(ExposureTechnique technique, double fixed_setting) {
  exposure::SchedulerConfig config;
  config.fixed_setting = fixed_setting;
  switch (technique) {
    case ExposureTechnique::kAuto:
      config.mode = exposure::ExposureMode::kAuto;
      break;
    case ExposureTechnique::kFixedDark:
    case ExposureTechnique::kFixedLit:
    case ExposureTechnique::kFixed:
      config.mode = exposure::ExposureMode::kFixed;
      break;
    case ExposureTechnique::kPaper:
      config.limits = exposure::LimitsMode::kPaper;
      break;
    case ExposureTechnique::kFullBracket:
      config.limits = exposure::LimitsMode::kFull;
      break;
    case ExposureTechnique::kAdaptive:
      config.limits = exposure::LimitsMode::kAdaptive;
      break;
  }
  return config;
}

std::vector<double> parseAutoTargets(const std::string& list) {
  std::vector<double> targets;
  for (const std::string& text : splitList(list)) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !(value >= exposure::ranges::kAutoTarget.min &&
                                 value <= exposure::ranges::kAutoTarget.max)) {
      std::ostringstream error;
      error << "--auto-targets: '" << text << "' is not a target in ["
            << exposure::ranges::kAutoTarget.min << ", " << exposure::ranges::kAutoTarget.max
            << "] (fraction of full scale)";
      throw std::invalid_argument(error.str());
    }
    if (std::find(targets.begin(), targets.end(), value) != targets.end()) {
      throw std::invalid_argument("--auto-targets: " + text + " given twice");
    }
    targets.push_back(value);
  }
  if (targets.empty()) throw std::invalid_argument("--auto-targets: no target in '" + list + "'");
  return targets;
}

std::string autoTargetNames(const std::vector<double>& targets) {
  std::vector<std::string> names;
  for (double t : targets) {
    std::ostringstream text;
    text << t;
    names.push_back(text.str());
  }
  return joinList(names);
}

exposure::Metering parseAutoMetering(const std::string& name) {
  return common::parseEnum(exposure::kMeteringNames, "--auto-metering", name);
}

std::vector<double> evenSettings(int count) {
  std::vector<double> settings;
  for (int i = 0; i < count; ++i) settings.push_back(100.0 * i / (count - 1));
  return settings;
}

}  // namespace hdr_stereo::eval
