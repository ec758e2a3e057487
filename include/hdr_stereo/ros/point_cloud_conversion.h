#pragma once

// sensor_msgs/PointCloud2 <-> the mapper's PointCloud (Eigen points), and
// stereo_node's organised cloud in stereo_image_proc's point_cloud2 layout.

#include <ros/time.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "hdr_stereo/mapping/depth_sensor_model.h"
#include "hdr_stereo/mapping/point_cloud.h"

namespace hdr_stereo_ros {

// The x, y, z of every point, whatever the other fields (ours, stereo_image_proc's
// x y z rgb, pcl's; FLOAT32 or FLOAT64; organised clouds keep their NaN points, which the
// integrator drops). Throws std::invalid_argument when a field is missing or of another type, or
// the data is shorter than the header says.
hdr_stereo::mapping::PointCloud fromPointCloud2(const sensor_msgs::PointCloud2& msg);

// The fields of a point's depth uncertainty (mapping::PointUncertainty), FLOAT32 [m].
inline constexpr const char* kRangeSigmaField = "range_sigma";
inline constexpr const char* kFootprintField = "footprint";

// The uncertainty of every point, in fromPointCloud2's order, when the cloud has
// FLOAT32 range_sigma and footprint fields (stereo_node's); empty otherwise
// (stereo_image_proc's, pcl's, or a malformed cloud): the mapper then uses the
// constant sensor model.
hdr_stereo::mapping::CloudUncertainty uncertaintyFromPointCloud2(
    const sensor_msgs::PointCloud2& msg);

// An unorganised cloud of FLOAT32 x, y, z (pcl::PointXYZ layout, 16 bytes a point).
sensor_msgs::PointCloud2 toPointCloud2(const std::vector<Eigen::Vector3f>& points,
                                       const std::string& frame_id, const ros::Time& stamp);

// stereo_image_proc's point_cloud2 layout, field for field: organised
// (height x width), FLOAT32 x y z [m] (left optical frame) at offsets 0 4 8,
// rgb at 16 (the left rectified grey level g packed as 0x00gggggg, as
// stereo_image_proc packs a mono8 image; pcl::PointXYZRGB reads it), point_step
// 32; x y z NaN where there is no valid disparity (rgb filled everywhere, as
// stereo_image_proc does); is_dense = false. confidence: when not null, an extra
// FLOAT32 field `confidence` [confidence units] at offset 20, inside the same
// 32 bytes (consumers that ignore it see the same cloud). uncertainty: when not
// null (one per pixel, row-major), FLOAT32 fields range_sigma and footprint at
// offsets 24 and 28, the same way.
sensor_msgs::PointCloud2 toStereoPointCloud2(
    const cv::Mat& points, const cv::Mat& intensity, const cv::Mat* confidence,
    const std_msgs::Header& header,
    const hdr_stereo::mapping::CloudUncertainty* uncertainty = nullptr);

}  // namespace hdr_stereo_ros
