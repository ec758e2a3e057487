#pragma once

// StereoCameraModel <-> sensor_msgs/CameraInfo, with stereo_image_proc's
// conventions: rectified images, P of the right eye holds Tx = -fx * baseline.

#include <sensor_msgs/CameraInfo.h>

#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo_ros {

enum class Eye { kLeft, kRight };

sensor_msgs::CameraInfo toCameraInfo(const hdr_stereo::StereoCameraModel& model, Eye eye,
                                     const std::string& frame_id);

// The stereo model of a rectified pair of camera infos. Throws
// std::invalid_argument naming what is inconsistent (sizes, intrinsics, Tx).
hdr_stereo::StereoCameraModel fromCameraInfo(const sensor_msgs::CameraInfo& left,
                                             const sensor_msgs::CameraInfo& right);

}  // namespace hdr_stereo_ros
