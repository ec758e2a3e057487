#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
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

// An axis-aligned box of the map frame [m], bounds included: octomap_server's
// pointcloud_min_x .. pointcloud_max_z pass-through filter (unbounded by
// default). A point outside is neither a hit nor the end of a free ray, as in
// octomap_server, which filters before inserting; a non-finite one is in no box.
struct PointBox {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());
  Eigen::Vector3f max = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  bool contains(const Eigen::Vector3f& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  bool bounded() const { return !(min.array().isInf().all() && max.array().isInf().all()); }
};

}  // namespace hdr_stereo::mapping
