#include "rig_tf.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <sstream>

#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

Eigen::Isometry3d parseMount(const std::string& name, const std::string& text) {
  std::istringstream in(text);
  double v[6];
  for (double& value : v) {
    if (!(in >> value) || !std::isfinite(value)) {
      throw hdr_stereo_ros::ParameterError(
          "parameter ~" + name + " = \"" + text +
          "\" must be six numbers \"x y z yaw pitch roll\" (m, rad; static_transform_publisher's "
          "order), e.g. \"" +
          RigTf::kDefaultMount + "\"");
    }
  }
  std::string rest;
  if (in >> rest) {
    throw hdr_stereo_ros::ParameterError("parameter ~" + name + " = \"" + text +
                                         "\" has more than six numbers \"x y z yaw pitch roll\"");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.linear() = (Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

RigTf::RigTf(const ros::NodeHandle& pnh, const std::string& camera_frame, bool simulated)
    : world_frame_(hdr_stereo_ros::typedParam(pnh, "world_frame", "world")),
      base_frame_(hdr_stereo_ros::typedParam(pnh, "base_frame", "base_link")),
      camera_frame_(camera_frame),
      base_from_camera_(
          parseMount("mount", hdr_stereo_ros::typedParam(pnh, "mount", kDefaultMount))) {
  if (base_frame_.empty() || base_frame_ == camera_frame_ || base_frame_ == world_frame_) {
    throw hdr_stereo_ros::ParameterError(
        "parameter ~base_frame = \"" + base_frame_ +
        "\" must name a frame of its own, neither ~world_frame \"" + world_frame_ +
        "\" nor ~frame_id \"" + camera_frame_ + "\"");
  }
  if (simulated) broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  if (hdr_stereo_ros::typedParam(pnh, "publish_mount", simulated)) {
    static_broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    geometry_msgs::TransformStamped mount = tf2::eigenToTransform(base_from_camera_);
    mount.header.stamp = ros::Time::now();
    mount.header.frame_id = base_frame_;
    mount.child_frame_id = camera_frame_;
    static_broadcaster_->sendTransform(mount);
  }
}

void RigTf::publishPose(const Eigen::Isometry3d& world_from_camera, const ros::Time& stamp) {
  if (!broadcaster_) return;
  geometry_msgs::TransformStamped pose =
      tf2::eigenToTransform(world_from_camera * base_from_camera_.inverse());
  pose.header.stamp = stamp;
  pose.header.frame_id = world_frame_;
  pose.child_frame_id = base_frame_;
  broadcaster_->sendTransform(pose);
}

}  // namespace hdr_stereo_ros
