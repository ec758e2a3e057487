#pragma once

// StereoCameraModel <-> sensor_msgs/CameraInfo, with stereo_image_proc's
// conventions: rectified images, P of the right eye holds Tx = -fx * baseline.

#include <sensor_msgs/CameraInfo.h>

#include <cstdint>
#include <string>
#include <utility>

#include "hdr_stereo/common/stereo_camera_model.h"

namespace hdr_stereo_ros {

enum class Eye { kLeft, kRight };

sensor_msgs::CameraInfo toCameraInfo(const hdr_stereo::StereoCameraModel& model, Eye eye,
                                     const std::string& frame_id);

// The stereo model of a rectified pair of camera infos, for the images as
// published: binning and ROI applied as image_geometry's PinholeCameraModel
// applies them (fx, Tx and cx - roi.x_offset divided by binning_x, likewise in
// y; the size is the ROI's over the binning; binning 0 or 1 and an all-zero
// ROI: none). Throws std::invalid_argument naming what is inconsistent
// (sizes, binning, ROI, intrinsics, Tx) and nothing else.
hdr_stereo::StereoCameraModel fromCameraInfo(const sensor_msgs::CameraInfo& left,
                                             const sensor_msgs::CameraInfo& right);

// The size of the images `info` describes: its ROI (all zero: the full
// width x height) over its binning.
std::pair<std::uint32_t, std::uint32_t> imageSizeOf(const sensor_msgs::CameraInfo& info);

// " (roi W x H at X, Y, binning BX x BY)" when `info` has a ROI or binning,
// else "": for messages about the size.
std::string cameraInfoSizeNote(const sensor_msgs::CameraInfo& info);

// stereo_image_proc's cx_left - cx_right, in the published images' pixels
// (after ROI and binning).
double principalPointOffset(const sensor_msgs::CameraInfo& left,
                            const sensor_msgs::CameraInfo& right);

}  // namespace hdr_stereo_ros
