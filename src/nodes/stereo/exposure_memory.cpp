#include "exposure_memory.h"

namespace hdr_stereo_ros {

void ExposureMemory::remember(const hdr_stereo::ExposureInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(mutex_);
  infos_.push_back(info);
  if (infos_.size() > capacity_) infos_.pop_front();
}

hdr_stereo::ExposureInfoConstPtr ExposureMemory::at(const ros::Time& stamp) const {
  std::lock_guard<std::mutex> lock(mutex_);
  // Newest first: the frame being matched is usually among the last ones.
  for (auto it = infos_.rbegin(); it != infos_.rend(); ++it) {
    if ((*it)->header.stamp == stamp) return *it;
  }
  return nullptr;
}

}  // namespace hdr_stereo_ros
