// hdr_stereo/stereo: stereo_node as a nodelet, a drop-in for
// stereo_image_proc/disparity (+ point_cloud2) in an existing manager; its
// callbacks run on the manager's single-threaded queue for this nodelet.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"
#include "stereo.h"

namespace hdr_stereo_ros {

class StereoNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    keepFrameBuffersMapped();
    try {
      stereo_ = std::make_unique<Stereo>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const ParameterError& error) {
      NODELET_FATAL("stereo_node: %s", error.what());
      throw;
    }
  }

  std::unique_ptr<Stereo> stereo_;
};

}  // namespace hdr_stereo_ros

PLUGINLIB_EXPORT_CLASS(hdr_stereo_ros::StereoNodelet, nodelet::Nodelet)
