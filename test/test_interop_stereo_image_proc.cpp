// Our stereo_node next to Debian's stereo_image_proc on the same frames of our
// sim camera (test/interop_stereo_image_proc.test): stereo_image_proc rectifies
// the camera's raw images and our node matches them (it gets disparities out
// of them); where both call a pixel valid the disparities agree; our points2
// has stereo_image_proc's fields, field for field; the mapper's cloud reader
// takes stereo_image_proc's cloud.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

#include "hdr_stereo/ros/point_cloud_conversion.h"

namespace {

using stereo_msgs::DisparityImageConstPtr;

float at(const stereo_msgs::DisparityImage& d, std::size_t i) {
  float v;
  std::memcpy(&v, &d.image.data[i * sizeof(float)], sizeof(v));
  return v;
}

bool valid(const stereo_msgs::DisparityImage& d, float v) {
  return std::isfinite(v) && v >= d.min_disparity && v <= d.max_disparity;
}

TEST(InteropStereoImageProc, SameFramesAgreeWhereBothAreValid) {
  ros::NodeHandle nh;
  std::map<ros::Time, DisparityImageConstPtr> theirs, ours;
  sensor_msgs::PointCloud2ConstPtr their_cloud, our_cloud;
  ros::Subscriber a = nh.subscribe<stereo_msgs::DisparityImage>(
      "/stereo/disparity", 10,
      [&](const DisparityImageConstPtr& d) { theirs[d->header.stamp] = d; });
  ros::Subscriber b = nh.subscribe<stereo_msgs::DisparityImage>(
      "/ours/disparity", 10, [&](const DisparityImageConstPtr& d) { ours[d->header.stamp] = d; });
  ros::Subscriber c = nh.subscribe<sensor_msgs::PointCloud2>(
      "/stereo/points2", 2, [&](const sensor_msgs::PointCloud2ConstPtr& p) { their_cloud = p; });
  ros::Subscriber e = nh.subscribe<sensor_msgs::PointCloud2>(
      "/ours/points2", 2, [&](const sensor_msgs::PointCloud2ConstPtr& p) { our_cloud = p; });

  constexpr std::size_t kFrames = 6;
  std::vector<ros::Time> common;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(200.0);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::WallDuration(0.05).sleep();
    ros::spinOnce();
    common.clear();
    for (const auto& [stamp, d] : ours) {
      if (theirs.count(stamp)) common.push_back(stamp);
    }
    if (common.size() >= kFrames && their_cloud && our_cloud) break;
  }
  ASSERT_GE(common.size(), kFrames) << "frames: ours " << ours.size() << ", stereo_image_proc "
                                    << theirs.size() << ", both " << common.size();

  std::size_t both = 0, ours_only = 0, theirs_only = 0, within = 0, frames_matched = 0;
  double sum_abs = 0.0;
  for (const ros::Time& stamp : common) {
    const auto& o = *ours[stamp];
    const auto& t = *theirs[stamp];
    ASSERT_EQ(o.image.width, t.image.width);
    ASSERT_EQ(o.image.height, t.image.height);
    EXPECT_FLOAT_EQ(o.f, t.f);
    EXPECT_FLOAT_EQ(o.T, t.T);
    EXPECT_FLOAT_EQ(o.min_disparity, t.min_disparity);
    EXPECT_FLOAT_EQ(o.max_disparity, t.max_disparity);
    EXPECT_FLOAT_EQ(o.delta_d, t.delta_d);
    std::size_t our_valid = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(o.image.width) * o.image.height; ++i) {
      const float ov = at(o, i), tv = at(t, i);
      const bool ok_o = valid(o, ov), ok_t = valid(t, tv);
      our_valid += ok_o;
      if (ok_o && ok_t) {
        ++both;
        const double diff = std::abs(static_cast<double>(ov) - tv);
        sum_abs += diff;
        // stereo_image_proc quantises to delta_d = 1/16 px (StereoBM's fixed
        // point, rounded up by its (x + 15) >> 4): a same minimum and the same
        // V fit differ by less than one step of 1/16.
        within += diff <= 1.0 / 16.0 + 1e-4;
      } else if (ok_o) {
        ++ours_only;
      } else if (ok_t) {
        ++theirs_only;
      }
    }
    // Our node matched Debian's rectified images: valid pixels, not an empty frame.
    frames_matched += our_valid > 0.05 * o.image.width * o.image.height;
  }
  std::printf(
      "both valid %zu, ours only %zu, stereo_image_proc only %zu, mean |diff| %.4f px, "
      "within 1/16 px %.4f\n",
      both, ours_only, theirs_only, both ? sum_abs / both : 0.0,
      both ? static_cast<double>(within) / both : 0.0);
  EXPECT_GE(frames_matched, kFrames / 2) << "our node found few valid pixels in Debian's images";
  ASSERT_GT(both, 10000u);
  // The same SAD on the same x-Sobel images: the same integer minimum almost
  // everywhere; the rest are pixels where the two take different sides of a
  // near tie (uniqueness, or our left-right check keeping another minimum).
  EXPECT_GE(static_cast<double>(within) / both, 0.99);
  EXPECT_LT(sum_abs / both, 0.05);

  // points2: stereo_image_proc's layout, field for field, then the depth
  // sensor model's range_sigma and footprint inside the same point_step.
  ASSERT_EQ(our_cloud->fields.size(), their_cloud->fields.size() + 2);
  EXPECT_EQ(our_cloud->fields[their_cloud->fields.size()].name, "range_sigma");
  EXPECT_EQ(our_cloud->fields[their_cloud->fields.size() + 1].name, "footprint");
  for (std::size_t i = 0; i < their_cloud->fields.size(); ++i) {
    EXPECT_EQ(our_cloud->fields[i].name, their_cloud->fields[i].name);
    EXPECT_EQ(our_cloud->fields[i].offset, their_cloud->fields[i].offset);
    EXPECT_EQ(our_cloud->fields[i].datatype, their_cloud->fields[i].datatype);
    EXPECT_EQ(our_cloud->fields[i].count, their_cloud->fields[i].count);
  }
  EXPECT_EQ(our_cloud->point_step, their_cloud->point_step);
  EXPECT_EQ(our_cloud->height, their_cloud->height);
  EXPECT_EQ(our_cloud->width, their_cloud->width);
  EXPECT_EQ(our_cloud->is_dense, their_cloud->is_dense);

  // The mapper reads stereo_image_proc's cloud.
  const auto points = hdr_stereo_ros::fromPointCloud2(*their_cloud);
  EXPECT_EQ(points.size(), static_cast<std::size_t>(their_cloud->width) * their_cloud->height);
  const auto finite = std::count_if(points.begin(), points.end(),
                                    [](const Eigen::Vector3f& p) { return p.allFinite(); });
  EXPECT_GT(finite, 1000);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_interop_stereo_image_proc");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
