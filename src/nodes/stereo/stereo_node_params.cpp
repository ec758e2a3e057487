#include "stereo_node_params.h"

#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

StereoNodeParams readStereoNodeParams(const ros::NodeHandle& pnh) {
  StereoNodeParams params;
  params.queue_size = boundedParam(pnh, "queue_size", 5, 1, 1000, "messages");
  // Live: the newest frame of each input (1), a busy matcher skips stale ones.
  // A bag replay wants every frame: a queue that holds the player's burst.
  params.input_queue_size = boundedParam(pnh, "input_queue_size", 1, 1, 1000, "messages");
  params.approximate_sync = typedParam(pnh, "approximate_sync", false);
  params.rectify = typedParam(pnh, "rectify", false);
  params.confidence_encoding = choiceParam(pnh, "confidence_encoding", "32FC1", {"32FC1", "16UC1"});
  params.cloud_confidence = typedParam(pnh, "cloud_confidence", false);
  params.merge_frames = boundedParam(pnh, "merge_frames", 5, 1, 1000, "frames");
  params.threads = boundedParam(pnh, "threads", 0, 0, 64, "(0: OpenCV's count)");
  // As stereo_image_proc's sync warning (10 s by default).
  params.sync_check_period_s = boundedParam(pnh, "sync_check_period", 10.0, 0.5, 3600.0, "s");
  return params;
}

}  // namespace hdr_stereo_ros
