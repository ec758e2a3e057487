#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace hdr_stereo::mapping {

// A point cloud as the mapper consumes it: 3-D points [m] in one frame. Single
// precision like sensor_msgs/PointCloud2 and OctoMap's point3d, so that keys are
// computed from exactly the values OctoMap would see. Points may be NaN or
// infinite (unknown disparities of an organised cloud); the integrator drops them.
using PointCloud = std::vector<Eigen::Vector3f>;

// The cloud expressed in the frame of `pose` (pose maps cloud coordinates to the
// target frame, e.g. world <- camera optical). Non-finite points stay non-finite.
PointCloud transformCloud(const PointCloud& cloud, const Eigen::Isometry3d& pose);

}  // namespace hdr_stereo::mapping
