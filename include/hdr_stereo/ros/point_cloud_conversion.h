#pragma once

// sensor_msgs/PointCloud2 <-> the mapper's PointCloud (Eigen points).

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

#include "hdr_stereo/mapping/point_cloud.h"

namespace hdr_stereo_ros {

// The x, y, z of every point (FLOAT32 or FLOAT64 fields; organised clouds keep
// their NaN points, which the integrator drops). Throws std::invalid_argument
// when a field is missing or of another type, or the data is shorter than the
// header says.
hdr_stereo::mapping::PointCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg);

// An unorganised cloud of FLOAT32 x, y, z (pcl::PointXYZ layout, 16 bytes a point).
sensor_msgs::PointCloud2 toPointCloud2(const std::vector<Eigen::Vector3f>& points,
                                       const std::string& frame_id, const ros::Time& stamp);

}  // namespace hdr_stereo_ros
