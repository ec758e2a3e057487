// hdr_stereo/soak_monitor: soak_monitor (soak_monitor.h) as a nodelet in the
// pipeline's manager (launch/soak.launch), so that points2 reaches it as the
// stereo nodelet's shared pointer. Its end shuts the manager down with it.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "hdr_stereo/ros/parameters.h"
#include "soak_monitor.h"

namespace hdr_stereo_ros::soak {

class SoakMonitorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      monitor_ = std::make_unique<SoakMonitor>(getNodeHandle(), getPrivateNodeHandle(), true);
    } catch (const ParameterError& error) {
      NODELET_FATAL("soak_monitor: %s", error.what());
      throw;
    }
  }

  std::unique_ptr<SoakMonitor> monitor_;
};

}  // namespace hdr_stereo_ros::soak

PLUGINLIB_EXPORT_CLASS(hdr_stereo_ros::soak::SoakMonitorNodelet, nodelet::Nodelet)
