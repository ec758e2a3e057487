#include "hdr_stereo/mapping/point_cloud.h"

namespace hdr_stereo::mapping {

PointCloud transformCloud(const PointCloud& cloud, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3f rotation = pose.rotation().cast<float>();
  const Eigen::Vector3f translation = pose.translation().cast<float>();
  PointCloud out;
  out.reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud) out.push_back(rotation * p + translation);
  return out;
}

}  // namespace hdr_stereo::mapping
