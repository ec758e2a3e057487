// camera_node (dc1394 backend, fake bus, no delays configured): the response
// delay the backend measures on opening reaches the scheduler. Frames before
// the measurement ends say DELAY_ASSUMED (the backend's default), frames after
// it DELAY_MEASURED with the measured delay, and the adaptive probe's frames
// then carry consecutive sample indices (a probe of 8 settings in 8 frames,
// which it only does with a delay it can rely on).
#include <gtest/gtest.h>
#include <hdr_stereo/ExposureInfo.h>
#include <ros/ros.h>

#include <vector>

#include "ros_wait.h"

namespace {

TEST(CameraNodeDc1394Delay, TheMeasuredDelayReachesTheScheduler) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double duration = pnh.param("duration", 6.0);
  const double rate = pnh.param("frame_rate", 30.0);
  const int delay_frames = pnh.param("delay_frames", 3);

  std::vector<hdr_stereo::ExposureInfo> infos;
  auto sub = nh.subscribe<hdr_stereo::ExposureInfo>(
      "exposure_info", 1000,
      [&](const hdr_stereo::ExposureInfo::ConstPtr& info) { infos.push_back(*info); });
  hdr_stereo::test::spinFor(duration);
  ASSERT_GT(infos.size(), 60u) << "camera_node published too few frames";

  size_t assumed = 0, first_measured = infos.size(), measured_after = 0;
  for (size_t i = 0; i < infos.size(); ++i) {
    const auto source = infos[i].response_delay_source;
    if (first_measured == infos.size()) {
      if (source == hdr_stereo::ExposureInfo::DELAY_MEASURED) {
        first_measured = i;
      } else {
        EXPECT_EQ(source, hdr_stereo::ExposureInfo::DELAY_ASSUMED) << "frame " << i;
        ++assumed;
      }
      continue;
    }
    EXPECT_EQ(source, hdr_stereo::ExposureInfo::DELAY_MEASURED) << "frame " << i;
    EXPECT_NEAR(infos[i].response_delay_s, delay_frames / rate, 1e-3) << "frame " << i;
    ++measured_after;
  }
  EXPECT_GT(assumed, 0u) << "no frame before the measurement said DELAY_ASSUMED";
  ASSERT_LT(first_measured, infos.size()) << "no frame said DELAY_MEASURED";
  EXPECT_GT(measured_after, 30u);

  // After the measurement, a probe's sample frames come one after another:
  // some run of frames with sample indices 0, 1, 2, .. on consecutive frames.
  int longest = 0, run = 0;
  for (size_t i = first_measured + 1; i < infos.size(); ++i) {
    const bool probe = infos[i].mode == hdr_stereo::ExposureInfo::MODE_PROBE;
    const bool next = probe && infos[i - 1].mode == hdr_stereo::ExposureInfo::MODE_PROBE &&
                      infos[i].set_index == infos[i - 1].set_index + 1 &&
                      infos[i].merge == hdr_stereo::ExposureInfo::MERGE_SET;
    run = next ? run + 1 : 0;
    longest = std::max(longest, run + (probe ? 1 : 0));
  }
  EXPECT_GE(longest, 8) << "no probe of 8 settings on consecutive frames after the measurement";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_dc1394_delay");
  return RUN_ALL_TESTS();
}
