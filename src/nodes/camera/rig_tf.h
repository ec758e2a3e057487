#pragma once

// The stereo head in tf, as a robot's sensor is: the camera mount
// base_link -> stereo_optical once, latched on /tf_static (what a
// static_transform_publisher or robot_state_publisher would publish), and on
// the simulator also the vehicle's pose world -> base_link every frame. The
// simulator knows the optical frame's pose; base_link is that pose through
// the inverse of the mount, so world -> base_link -> stereo_optical is the
// simulator's pose whatever the mount.
//
// Private parameters: ~base_frame (base_link), ~mount ("x y z yaw pitch roll"
// in m and rad, static_transform_publisher's order; default: the optical
// frame 1.2 m above base_link looking along its x axis), ~publish_mount
// (default true on the simulator, false on cameras: a robot's URDF usually
// has the camera), ~world_frame (world; simulator only).

#include <ros/node_handle.h>
#include <ros/time.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>

namespace hdr_stereo_ros {

// "x y z yaw pitch roll" as base_from_camera; throws
// hdr_stereo_ros::ParameterError naming ~`name` and the text unless it is six
// finite numbers.
Eigen::Isometry3d parseMount(const std::string& name, const std::string& text);

class RigTf {
 public:
  // Publishes the mount (with ~publish_mount) at once. Throws ParameterError.
  RigTf(const ros::NodeHandle& pnh, const std::string& camera_frame, bool simulated);

  // world -> base_link at `stamp` for the optical frame at `world_from_camera`.
  void publishPose(const Eigen::Isometry3d& world_from_camera, const ros::Time& stamp);

  static constexpr const char* kDefaultMount = "0 0 1.2 -1.5707963 0 -1.5707963";

 private:
  std::string world_frame_, base_frame_, camera_frame_;
  Eigen::Isometry3d base_from_camera_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> broadcaster_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_broadcaster_;
};

}  // namespace hdr_stereo_ros
