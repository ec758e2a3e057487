#pragma once

// The backends camera_node can drive, made from its private parameters:
// `sim` (the simulator, default) and `dc1394` (IIDC cameras on FireWire).

#include <ros/node_handle.h>

#include <memory>
#include <string>

#include "hdr_stereo/camera/dc1394_stereo_camera.h"
#include "hdr_stereo/camera/sim_camera_faults.h"
#include "hdr_stereo/camera/stereo_camera.h"

namespace hdr_stereo_ros {

struct Backend {
  std::unique_ptr<hdr_stereo::camera::StereoCamera> camera;
  // Set on the dc1394 backend: it can run the camera's own auto exposure.
  hdr_stereo::camera::Dc1394StereoCamera* dc1394 = nullptr;
  // Set on the sim backend with ~fault_* parameters: the faults it injects.
  hdr_stereo::camera::FaultySimStereoCamera* sim_faults = nullptr;
  bool simulated = false;
  double response_delay_s = 0.2;  // command to first frame taken with it [s]
  std::string hardware_id;        // for diagnostics
};

// Throw hdr_stereo_ros::ParameterError naming a bad parameter and its range.
// `rate_factor`: the node's pacing (x real time, 0: as fast as possible), at
// which injected faults let wall time pass.
Backend makeSimBackend(const ros::NodeHandle& pnh, double rate_factor);
Backend makeDc1394Backend(const ros::NodeHandle& pnh);
// The same on another bus and clock (a fake bus in the node's tests).
Backend makeDc1394Backend(const ros::NodeHandle& pnh,
                          std::unique_ptr<hdr_stereo::camera::Dc1394Bus> bus,
                          hdr_stereo::camera::Dc1394StereoCamera::Clock clock,
                          hdr_stereo::camera::Dc1394StereoCamera::Sleep sleep);

}  // namespace hdr_stereo_ros
