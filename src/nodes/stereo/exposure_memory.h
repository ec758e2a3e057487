#pragma once

#include <hdr_stereo/ExposureInfo.h>
#include <ros/time.h>

#include <cstddef>
#include <deque>
#include <mutex>

namespace hdr_stereo_ros {

// The last ExposureInfos the camera sent, found again by the stamp of the
// frame they describe (they arrive on their own topic, before or after the
// images). Thread-safe: filled by the exposure_info subscriber, read by matching.
class ExposureMemory {
 public:
  explicit ExposureMemory(std::size_t capacity = 100) : capacity_(capacity) {}

  void remember(const hdr_stereo::ExposureInfoConstPtr& info);
  // nullptr when no ExposureInfo of this stamp is remembered.
  hdr_stereo::ExposureInfoConstPtr at(const ros::Time& stamp) const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<hdr_stereo::ExposureInfoConstPtr> infos_;
};

}  // namespace hdr_stereo_ros
