// hdr_stereo/camera: camera_node as a nodelet. The driver's grab loop runs on
// a thread of its own and serves its own callback queue between frames, as
// camera_node's main thread does; frames go out as shared pointers, so that
// the stereo nodelet in the same manager takes them without a copy.
#include <nodelet/nodelet.h>
#include <ros/callback_queue.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <thread>

#include "camera_driver.h"
#include "hdr_stereo/ros/frame_memory.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

class CameraNodelet : public nodelet::Nodelet {
 public:
  ~CameraNodelet() override {
    if (driver_) driver_->stop();
    if (grab_thread_.joinable()) grab_thread_.join();
  }

 private:
  void onInit() override {
    hdr_stereo_ros::keepFrameBuffersMapped();
    ros::NodeHandle nh = getNodeHandle();
    ros::NodeHandle pnh = getPrivateNodeHandle();
    nh.setCallbackQueue(&queue_);
    pnh.setCallbackQueue(&queue_);
    try {
      driver_ = std::make_unique<CameraDriver>(nh, pnh);
    } catch (const hdr_stereo_ros::ParameterError& error) {
      NODELET_FATAL("%s", error.what());
      throw;
    }
    grab_thread_ = std::thread([this] { driver_->spin(); });
  }

  ros::CallbackQueue queue_;  // outlives the driver's subscriptions
  std::unique_ptr<CameraDriver> driver_;
  std::thread grab_thread_;
};

}  // namespace hdr_stereo_ros

PLUGINLIB_EXPORT_CLASS(hdr_stereo_ros::CameraNodelet, nodelet::Nodelet)
