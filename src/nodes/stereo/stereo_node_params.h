#pragma once

#include <ros/node_handle.h>

#include <string>

namespace hdr_stereo_ros {

// stereo_node's start-only parameters (the matcher's are cfg/Stereo.cfg's),
// each checked against its range at start; throws ParameterError naming it.
struct StereoNodeParams {
  int queue_size = 5;                 // synchronizer queue [messages]
  int input_queue_size = 1;           // subscriber queue of each input [messages]
  bool approximate_sync = false;      // ApproximateTime instead of ExactTime
  bool rectify = false;               // subscribe image_raw and rectify here
  std::string confidence_encoding;    // "32FC1" or "16UC1"
  bool cloud_confidence = false;      // points2 carries a confidence field
  int merge_frames = 5;               // frames of a grouped (non-bracket) merge
  int threads = 0;                    // matcher threads, 0: OpenCV's count
  double sync_check_period_s = 10.0;  // warn after this long without a pair

  // The image topic matched: image_raw with ~rectify, else image_rect.
  std::string imageTopic() const { return rectify ? "image_raw" : "image_rect"; }
};

StereoNodeParams readStereoNodeParams(const ros::NodeHandle& pnh);

}  // namespace hdr_stereo_ros
