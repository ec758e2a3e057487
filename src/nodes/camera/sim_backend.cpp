// Parameters of the sim backend, checked at start.
#include <XmlRpcValue.h>

#include <stdexcept>

#include "backend.h"
#include "hdr_stereo/camera/sim_stereo_camera.h"
#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo_camera {
namespace {

// A shipped scene by name ("corner_lamp"), or a file path.
double number(const XmlRpc::XmlRpcValue& value) {
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(value);
  throw hdr_stereo_ros::ParameterError("");
}

// ~lamp_schedules: {lamp name: [on, off, on, off, ...]} in scene time [s].
std::map<std::string, std::vector<hdr_stereo::sim::LampInterval>> lampSchedules(
    const ros::NodeHandle& pnh) {
  std::map<std::string, std::vector<hdr_stereo::sim::LampInterval>> schedules;
  XmlRpc::XmlRpcValue value;
  if (!pnh.getParam("lamp_schedules", value)) return schedules;
  const hdr_stereo_ros::ParameterError bad(
      "parameter ~lamp_schedules must be a dictionary {lamp name: [on, off, on, off, ...]} of "
      "increasing scene times [s]");
  if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct) throw bad;
  for (auto& [lamp, times] : value) {
    if (times.getType() != XmlRpc::XmlRpcValue::TypeArray || times.size() % 2 != 0) throw bad;
    std::vector<hdr_stereo::sim::LampInterval> intervals;
    double previous = -1e300;
    for (int i = 0; i < times.size(); i += 2) {
      try {
        intervals.push_back({number(times[i]), number(times[i + 1])});
      } catch (const hdr_stereo_ros::ParameterError&) {
        throw bad;
      }
      if (!(intervals.back().on_s >= previous && intervals.back().off_s >= intervals.back().on_s)) {
        throw bad;
      }
      previous = intervals.back().off_s;
    }
    schedules[lamp] = intervals;
  }
  return schedules;
}

}  // namespace

Backend makeSimBackend(const ros::NodeHandle& pnh) {
  using hdr_stereo_ros::boundedParam;
  hdr_stereo::camera::SimStereoCameraOptions options;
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
  auto camera = hdr_stereo::camera::SimStereoCamera::create(hdr_stereo::sim::resolveScenePath(scene), options, &error);
  if (!camera) throw hdr_stereo_ros::ParameterError("parameter ~scene = '" + scene + "': " + error);
  backend.hardware_id = "sim " + scene + " seed " + std::to_string(options.seed);
  backend.simulated = true;
  backend.camera = std::move(camera);
  return backend;
}

}  // namespace hdr_stereo_camera
