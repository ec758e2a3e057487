// Parameters of the sim backend, checked at start.
#include <XmlRpcValue.h>

#include <algorithm>
#include <stdexcept>

#include "backend.h"
#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo_ros {
namespace {

// ~lamp_schedules: {lamp name: "on:off,on:off,..."} in scene time [s] (the
// simulator's text form: "10:20", "off", "on").
std::map<std::string, std::vector<hdr_stereo::sim::LampInterval>> lampSchedules(
    const ros::NodeHandle& pnh) {
  std::map<std::string, std::vector<hdr_stereo::sim::LampInterval>> schedules;
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam("lamp_schedules", value)) return schedules;
  const std::string form =
      "parameter ~lamp_schedules must be a dictionary {lamp name: \"on:off,on:off,...\"} of "
      "scene times [s], e.g. {halogen: \"10:20\"}";
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    throw hdr_stereo_ros::ParameterError(form);
  }
  for (auto& [lamp, text] : value) {
    if (text.getType() != XmlRpc::XmlRpcValue::TypeString) {
      throw hdr_stereo_ros::ParameterError(form);
    }
    try {
      schedules[lamp] = hdr_stereo::sim::parseLampSchedule(static_cast<std::string>(text));
    } catch (const std::exception& e) {
      throw hdr_stereo_ros::ParameterError("parameter ~lamp_schedules/" + lamp + ": " + e.what());
    }
  }
  return schedules;
}

// ~fault_drop_frames: a list of frame numbers (0 at scene time 0).
std::vector<uint64_t> dropFrames(const ros::NodeHandle& pnh) {
  std::vector<uint64_t> frames;
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam("fault_drop_frames", value)) return frames;
  const std::string form =
      "parameter ~fault_drop_frames must be a list of frame numbers in [0, 1e9] (0 at scene "
      "time 0), e.g. [30, 31, 75]";
  if (value.getType() != XmlRpc::XmlRpcValue::TypeArray) throw hdr_stereo_ros::ParameterError(form);
  for (int i = 0; i < value.size(); ++i) {
    if (value[i].getType() != XmlRpc::XmlRpcValue::TypeInt || static_cast<int>(value[i]) < 0 ||
        static_cast<int>(value[i]) > 1000000000) {
      throw hdr_stereo_ros::ParameterError(form + "; element " + std::to_string(i) + " is " +
                                           value[i].toXml());
    }
    frames.push_back(static_cast<uint64_t>(static_cast<int>(value[i])));
  }
  return frames;
}

// Camera faults to inject (doc/reliability.md, "Camera faults"); false when
// no ~fault_* parameter is set (the camera is then the plain simulator).
bool simCameraFaults(const ros::NodeHandle& pnh, hdr_stereo::camera::SimCameraFaults* faults) {
  using hdr_stereo_ros::boundedParam;
  auto& f = *faults;
  f.drop_frames = dropFrames(pnh);
  f.drop_probability =
      boundedParam(pnh, "fault_drop_probability", 0.0, 0.0, 0.9, "(of each frame)");
  f.seed = static_cast<uint64_t>(boundedParam(pnh, "fault_seed", 1, 0, 1 << 30));
  f.stall_at_s = boundedParam(pnh, "fault_stall_at", -1.0, -1.0, 1e6, "s of scene time (-1: none)");
  f.stall_duration_s = boundedParam(pnh, "fault_stall_duration", 0.0, 0.0, 600.0, "s");
  f.disconnect_at_s =
      boundedParam(pnh, "fault_disconnect_at", -1.0, -1.0, 1e6, "s of scene time (-1: none)");
  f.disconnect_duration_s = boundedParam(pnh, "fault_disconnect_duration", 0.0, 0.0, 600.0, "s");
  f.fail_exposure_command = static_cast<uint64_t>(boundedParam(
      pnh, "fault_fail_exposure_command", 0, 0, 1000000000, "(the N-th command; 0: none)"));
  f.fail_exposure_fraction =
      boundedParam(pnh, "fault_fail_exposure_fraction", 0.0, 0.0, 0.9, "(of each command)");
  f.max_consecutive_failures =
      boundedParam(pnh, "max_consecutive_failures", f.max_consecutive_failures, 1, 1000, "frames");
  f.retry_period_s = boundedParam(pnh, "retry_period", f.retry_period_s, 0.1, 60.0, "s");
  const std::string error = f.validate();
  if (!error.empty()) throw hdr_stereo_ros::ParameterError("parameter ~" + error);
  return !f.drop_frames.empty() || f.drop_probability > 0.0 || f.stall_at_s >= 0.0 ||
         f.disconnect_at_s >= 0.0 || f.fail_exposure_command > 0 || f.fail_exposure_fraction > 0.0;
}

}  // namespace

Backend makeSimBackend(const ros::NodeHandle& pnh, double rate_factor) {
  using hdr_stereo_ros::boundedParam;
  hdr_stereo::camera::SimStereoCameraOptions options;
  // ~camera: the simulated camera preset (doc/simulator.md); the launch files
  // default to realistic, the node to ideal (the simulator its tests were written on).
  const std::string preset = hdr_stereo_ros::choiceParam(
      pnh, "camera", "ideal",
      hdr_stereo::common::enumNameList(hdr_stereo::camera::kSimCameraPresetNames));
  hdr_stereo::camera::applySimCameraPreset(hdr_stereo::camera::parseSimCameraPreset(preset),
                                           &options);
  // ~camera_without: effects of the preset taken back, "a,b" (the names of
  // drive_experiment --without), to tell which one a run turns on.
  const std::string without = hdr_stereo_ros::typedParam(pnh, "camera_without", std::string());
  std::string effects_left_out;
  for (size_t start = 0; start < without.size();) {
    const size_t comma = std::min(without.find(',', start), without.size());
    const std::string effect = without.substr(start, comma - start);
    start = comma + 1;
    if (effect.empty()) continue;
    try {
      hdr_stereo::camera::withoutSimCameraEffect(effect, &options);
    } catch (const std::invalid_argument& e) {
      throw hdr_stereo_ros::ParameterError("parameter ~camera_without = '" + without +
                                           "': " + e.what());
    }
    effects_left_out += (effects_left_out.empty() ? "" : ",") + effect;
  }
  // ~camera_report_exposure: false withholds each eye's applied exposure (a
  // camera without read-back), so that the eyes' levels tell them apart.
  options.report_exposure =
      hdr_stereo_ros::typedParam(pnh, "camera_report_exposure", options.report_exposure);
  options.seed = static_cast<uint64_t>(boundedParam(pnh, "seed", 1, 0, 1 << 30));
  options.width = boundedParam(pnh, "width", options.width, 16, 4096, "pixels");
  options.height = boundedParam(pnh, "height", options.height, 16, 4096, "pixels");
  options.response_delay_s =
      boundedParam(pnh, "response_delay", options.response_delay_s, 0.0, 1.0, "s");
  options.frame_rate_hz =
      boundedParam(pnh, "frame_rate", 0.0, 0.0, 240.0, "Hz (0: the scene's frame rate)");
  options.lamp_schedules = lampSchedules(pnh);
  // Calibration and pose error, for experiments (off in both presets).
  options.right_rotation_deg =
      Eigen::Vector3d(boundedParam(pnh, "rectification_pitch_deg", 0.0, -5.0, 5.0, "deg"),
                      boundedParam(pnh, "rectification_yaw_deg", 0.0, -5.0, 5.0, "deg"),
                      boundedParam(pnh, "rectification_roll_deg", 0.0, -5.0, 5.0, "deg"));
  options.pose_noise.position_m_per_sqrt_m =
      boundedParam(pnh, "pose_noise_m_per_sqrt_m", 0.0, 0.0, 1.0, "m per sqrt(m) travelled");
  options.pose_noise.yaw_deg_per_sqrt_m =
      boundedParam(pnh, "pose_noise_deg_per_sqrt_m", 0.0, 0.0, 10.0, "deg per sqrt(m) travelled");
  const std::string scene = hdr_stereo_ros::typedParam(pnh, "scene", "corner_lamp");
  hdr_stereo::camera::SimCameraFaults faults;
  const bool faulty = simCameraFaults(pnh, &faults);

  Backend backend;
  std::string error;
  auto camera = hdr_stereo::camera::SimStereoCamera::create(
      hdr_stereo::sim::resolveScenePath(scene), options, &error);
  if (!camera) throw hdr_stereo_ros::ParameterError("parameter ~scene = '" + scene + "': " + error);
  backend.hardware_id = "sim " + scene + " (" + preset + " camera" +
                        (effects_left_out.empty() ? "" : " without " + effects_left_out) +
                        ") seed " + std::to_string(options.seed);
  backend.simulated = true;
  backend.response_delay_s = options.response_delay_s;
  if (faulty) {
    auto faulty_camera = std::make_unique<hdr_stereo::camera::FaultySimStereoCamera>(
        std::move(camera), faults, [rate_factor](double s) {
          if (rate_factor > 0.0 && s > 0.0) ros::WallDuration(s / rate_factor).sleep();
        });
    backend.sim_faults = faulty_camera.get();
    backend.hardware_id += " with injected faults";
    backend.camera = std::move(faulty_camera);
  } else {
    backend.camera = std::move(camera);
  }
  return backend;
}

}  // namespace hdr_stereo_ros
