// Parameters of the sim backend, checked at start.
#include <XmlRpcValue.h>

#include <stdexcept>

#include "backend.h"
#include "hdr_stereo/camera/sim_camera_preset.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo_camera {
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

}  // namespace

Backend makeSimBackend(const ros::NodeHandle& pnh) {
  using hdr_stereo_ros::boundedParam;
  hdr_stereo::camera::SimStereoCameraOptions options;
  // ~camera: the simulated camera preset (doc/simulator.md); the launch files
  // default to realistic, the node to ideal (the simulator its tests were written on).
  const std::string preset =
      hdr_stereo_ros::choiceParam(pnh, "camera", "ideal", {"ideal", "realistic"});
  hdr_stereo::camera::applySimCameraPreset(hdr_stereo::camera::parseSimCameraPreset(preset),
                                           &options);
  options.seed = static_cast<uint64_t>(boundedParam(pnh, "seed", 1, 0, 1 << 30));
  options.width = boundedParam(pnh, "width", options.width, 16, 4096, "pixels");
  options.height = boundedParam(pnh, "height", options.height, 16, 4096, "pixels");
  options.response_delay_s =
      boundedParam(pnh, "response_delay", options.response_delay_s, 0.0, 1.0, "s");
  options.frame_rate_hz =
      boundedParam(pnh, "frame_rate", 0.0, 0.0, 240.0, "Hz (0: the scene's frame rate)");
  options.lamp_schedules = lampSchedules(pnh);
  const std::string scene = pnh.param<std::string>("scene", "corner_lamp");

  Backend backend;
  std::string error;
  auto camera = hdr_stereo::camera::SimStereoCamera::create(
      hdr_stereo::sim::resolveScenePath(scene), options, &error);
  if (!camera) throw hdr_stereo_ros::ParameterError("parameter ~scene = '" + scene + "': " + error);
  backend.hardware_id =
      "sim " + scene + " (" + preset + " camera) seed " + std::to_string(options.seed);
  backend.simulated = true;
  backend.response_delay_s = options.response_delay_s;
  backend.camera = std::move(camera);
  return backend;
}

}  // namespace hdr_stereo_camera
