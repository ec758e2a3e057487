// rostest of stereo_node: a synthetic textured pair with a known disparity (and
// its camera infos and ExposureInfo) in; disparity, confidence, points2,
// disparity_stats and the merged disparity of an exposure cycle out. Bad frames
// (encoding, size, camera_info) must be dropped without stopping the node.
#include <gtest/gtest.h>
#include <hdr_stereo/DisparityStats.h>
#include <hdr_stereo/ExposureInfo.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <stereo_msgs/DisparityImage.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>

#include "hdr_stereo/ros/camera_info_conversion.h"
#include "ros_wait.h"

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr int kShift = 20;

struct Received {
  stereo_msgs::DisparityImageConstPtr disparity, merged;
  sensor_msgs::ImageConstPtr confidence;
  sensor_msgs::PointCloud2ConstPtr points;
  std::vector<hdr_stereo::DisparityStatsConstPtr> stats;
};

class StereoNodePipeline : public testing::Test {
 protected:
  void SetUp() override {
    left_pub_ = nh_.advertise<sensor_msgs::Image>("left/image_rect", 5);
    right_pub_ = nh_.advertise<sensor_msgs::Image>("right/image_rect", 5);
    left_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("left/camera_info", 5);
    right_info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("right/camera_info", 5);
    exposure_pub_ = nh_.advertise<hdr_stereo::ExposureInfo>("exposure_info", 5);
    subs_.push_back(nh_.subscribe<stereo_msgs::DisparityImage>(
        "disparity", 5,
        [this](const stereo_msgs::DisparityImageConstPtr& m) { got_.disparity = m; }));
    subs_.push_back(nh_.subscribe<stereo_msgs::DisparityImage>(
        "merged_disparity", 5,
        [this](const stereo_msgs::DisparityImageConstPtr& m) { got_.merged = m; }));
    subs_.push_back(nh_.subscribe<sensor_msgs::Image>(
        "confidence", 5, [this](const sensor_msgs::ImageConstPtr& m) { got_.confidence = m; }));
    subs_.push_back(nh_.subscribe<sensor_msgs::PointCloud2>(
        "points2", 5, [this](const sensor_msgs::PointCloud2ConstPtr& m) { got_.points = m; }));
    subs_.push_back(nh_.subscribe<hdr_stereo::DisparityStats>(
        "disparity_stats", 50,
        [this](const hdr_stereo::DisparityStatsConstPtr& m) { got_.stats.push_back(m); }));

    cv::Mat scene(kHeight, kWidth + kShift, CV_8UC1);
    cv::RNG rng(7);
    rng.fill(scene, cv::RNG::UNIFORM, 20, 236);
    cv::GaussianBlur(scene, scene, cv::Size(3, 3), 0.8);
    left_ = scene.colRange(0, kWidth).clone();
    right_ = scene.colRange(kShift, kShift + kWidth).clone();
    model_ = hdr_stereo::StereoCameraModel::reference(kWidth, kHeight);

    // Wait until stereo_node is connected to all inputs and outputs.
    hdr_stereo::test::spinUntil(
        [&] {
          return left_pub_.getNumSubscribers() > 0 && right_info_pub_.getNumSubscribers() > 0 &&
                 exposure_pub_.getNumSubscribers() > 0 && subs_[4].getNumPublishers() > 0 &&
                 subs_[3].getNumPublishers() > 0;
        },
        20.0, 0.05);
    ros::WallDuration(0.5).sleep();
  }

  sensor_msgs::Image toImage(const cv::Mat& grey, const std::string& encoding, ros::Time stamp) {
    sensor_msgs::Image image;
    image.header.stamp = stamp;
    image.header.frame_id = "stereo_optical";
    image.width = grey.cols;
    image.height = grey.rows;
    image.encoding = encoding;
    cv::Mat data = grey;
    if (encoding == sensor_msgs::image_encodings::RGB8 ||
        encoding == sensor_msgs::image_encodings::BGR8) {
      cv::cvtColor(grey, data, cv::COLOR_GRAY2RGB);
    }
    if (encoding == sensor_msgs::image_encodings::MONO16) grey.convertTo(data, CV_16UC1, 256);
    image.step = data.cols * data.elemSize();
    image.data.assign(data.datastart, data.dataend);
    return image;
  }

  // One frame; exposure_index < 0: no ExposureInfo.
  void publishFrame(ros::Time stamp, const std::string& encoding = "mono8", int exposure_index = -1,
                    int right_width = kWidth, bool nan_info = false, bool right_image = true,
                    bool binned = false, uint8_t transition = 0) {
    if (exposure_index >= 0) {
      hdr_stereo::ExposureInfo info;
      info.header.stamp = stamp;
      info.mode = hdr_stereo::ExposureInfo::MODE_BRACKET;
      info.effective_setting = 40.0 + exposure_index;
      info.transition = transition;
      info.right_effective_setting = info.effective_setting + (transition == 1 ? 14.3 : 0.0);
      if (transition != 0) info.merge = hdr_stereo::ExposureInfo::MERGE_NONE;
      info.cycle_index = exposure_index;
      info.n_exposures = 2;
      exposure_pub_.publish(info);
      ros::WallDuration(0.05).sleep();  // ExposureInfo arrives before its frame
    }
    auto left_info =
        hdr_stereo_ros::toCameraInfo(model_, hdr_stereo_ros::Eye::kLeft, "stereo_optical");
    auto right_info =
        hdr_stereo_ros::toCameraInfo(model_, hdr_stereo_ros::Eye::kRight, "stereo_optical");
    left_info.header.stamp = right_info.header.stamp = stamp;
    if (nan_info) right_info.P[3] = std::numeric_limits<double>::quiet_NaN();
    cv::Mat right = right_;
    if (right_width != kWidth) right = cv::Mat(kHeight, right_width, CV_8UC1, cv::Scalar(9));
    right_info.width = right.cols;
    if (binned) {
      // The same images described as 2x2-binned ones of a camera twice their size.
      for (auto* info : {&left_info, &right_info}) {
        info->width *= 2;
        info->height *= 2;
        info->binning_x = info->binning_y = 2;
        for (int i : {0, 2, 4, 5}) info->K[i] *= 2;
        for (int i : {0, 2, 3, 5, 6}) info->P[i] *= 2;
      }
    }
    left_pub_.publish(toImage(left_, encoding, stamp));
    if (right_image) right_pub_.publish(toImage(right, encoding, stamp));
    left_info_pub_.publish(left_info);
    right_info_pub_.publish(right_info);
  }

  bool waitUntil(const std::function<bool()>& done, double seconds = 10.0) {
    return hdr_stereo::test::spinUntil(done, seconds, 0.02);
  }

  ros::NodeHandle nh_;
  ros::Publisher left_pub_, right_pub_, left_info_pub_, right_info_pub_, exposure_pub_;
  std::vector<ros::Subscriber> subs_;
  Received got_;
  cv::Mat left_, right_;
  hdr_stereo::StereoCameraModel model_;
};

float floatAt(const std::vector<uint8_t>& data, size_t offset) {
  float value;
  std::memcpy(&value, &data[offset], sizeof(value));
  return value;
}

TEST_F(StereoNodePipeline, ImagesInDisparityPointsAndStatsOut) {
  const ros::Time stamp(100.0);
  publishFrame(stamp, "mono8", 0);
  ASSERT_TRUE(waitUntil([&] {
    return got_.disparity && got_.points && got_.confidence && !got_.stats.empty();
  })) << "no disparity/points2/confidence/disparity_stats within 10 s";

  // DisparityImage, stereo_image_proc's conventions.
  const auto disparity = got_.disparity;  // kept: later frames replace got_.disparity
  const auto& d = *disparity;
  EXPECT_EQ(d.header.stamp, stamp);
  EXPECT_EQ(d.image.encoding, "32FC1");
  EXPECT_EQ(d.image.width, static_cast<uint32_t>(kWidth));
  EXPECT_FLOAT_EQ(d.f, static_cast<float>(model_.fx));
  EXPECT_FLOAT_EQ(d.T, static_cast<float>(model_.baseline_m));
  EXPECT_FLOAT_EQ(d.min_disparity, 0.0f);
  EXPECT_FLOAT_EQ(d.max_disparity, 47.0f);
  EXPECT_FLOAT_EQ(d.delta_d, 1.0f / 16.0f);
  // The border search's first column (half - 1 + min_border_disparities 16),
  // not stereo_image_proc's 48 + 5 - 1: valid pixels start there.
  EXPECT_EQ(d.valid_window.x_offset, 5u - 1u + 16u);
  EXPECT_EQ(d.valid_window.y_offset, 5u);
  int valid = 0, wrong = 0;
  for (uint32_t y = 0; y < d.image.height; ++y) {
    for (uint32_t x = 0; x < d.image.width; ++x) {
      const float v = floatAt(d.image.data, y * d.image.step + 4 * x);
      if (v < d.min_disparity) continue;  // invalid
      ++valid;
      if (std::abs(v - kShift) >= 0.5f) ++wrong;
    }
  }
  EXPECT_GT(valid, 0.5 * d.valid_window.width * d.valid_window.height);
  EXPECT_EQ(wrong, 0);
  // The invalid top rows carry min_disparity - 1.
  EXPECT_FLOAT_EQ(floatAt(d.image.data, 0), -1.0f);

  // points2: organised, stereo_image_proc's x y z rgb (no confidence by
  // default) and each point's range_sigma and footprint for the mapper's depth
  // sensor model, depth fx B / d.
  const auto points = got_.points;
  const auto& p = *points;
  ASSERT_EQ(p.fields.size(), 6u);
  EXPECT_EQ(p.fields[3].name, "rgb");
  EXPECT_EQ(p.fields[4].name, "range_sigma");
  EXPECT_EQ(p.fields[4].offset, 24u);
  EXPECT_EQ(p.fields[5].name, "footprint");
  EXPECT_EQ(p.fields[5].offset, 28u);
  EXPECT_EQ(p.point_step, 32u);
  EXPECT_EQ(p.width, static_cast<uint32_t>(kWidth));
  EXPECT_EQ(p.height, static_cast<uint32_t>(kHeight));
  EXPECT_FALSE(p.is_dense);
  const size_t centre = (kHeight / 2) * p.row_step + (kWidth * 3 / 4) * p.point_step;
  const double depth = model_.depthFromDisparity(kShift);
  EXPECT_NEAR(floatAt(p.data, centre + 8), depth, 0.03 * depth);
  // The footprint is z / f (every pixel a point); the range sigma that of the
  // frame's measured noise, r^2 sigma_d / (f B) >= 0.
  EXPECT_NEAR(floatAt(p.data, centre + 28), depth / model_.fx, 0.03 * depth / model_.fx);
  EXPECT_GE(floatAt(p.data, centre + 24), 0.0f);
  EXPECT_TRUE(std::isnan(floatAt(p.data, 0)));

  // Confidence image.
  EXPECT_EQ(got_.confidence->encoding, "32FC1");
  EXPECT_EQ(got_.confidence->width, static_cast<uint32_t>(kWidth));

  // Stats of the same stamp, carrying the frame's exposure.
  const auto& s = *got_.stats.back();
  EXPECT_EQ(s.header.stamp, stamp);
  EXPECT_EQ(s.total_count, static_cast<uint32_t>(kWidth * kHeight));
  EXPECT_EQ(static_cast<int>(s.valid_count), valid);
  EXPECT_NEAR(s.valid_fraction, static_cast<double>(valid) / (kWidth * kHeight), 1e-9);
  EXPECT_GT(s.mean_confidence, 0.0);
  EXPECT_GT(s.processing_time_s, 0.0);
  EXPECT_TRUE(s.has_exposure);
  EXPECT_DOUBLE_EQ(s.exposure_setting, 40.0);

  // Second frame of the 2-exposure cycle: the merged disparity is published.
  publishFrame(ros::Time(100.04), "rgb8", 1);
  ASSERT_TRUE(waitUntil([&] { return static_cast<bool>(got_.merged); }))
      << "no merged_disparity after a complete cycle";
  EXPECT_EQ(got_.merged->header.stamp, ros::Time(100.04));
  EXPECT_FLOAT_EQ(got_.merged->f, d.f);
}

TEST_F(StereoNodePipeline, DropsBadFramesAndKeepsRunning) {
  // Spaced out: stereo_node's input queues hold one message per topic.
  publishFrame(ros::Time(200.0), "mono16");
  ros::WallDuration(0.3).sleep();
  publishFrame(ros::Time(200.04), "mono8", -1, kWidth - 8);
  ros::WallDuration(0.3).sleep();
  publishFrame(ros::Time(200.08), "mono8", -1, kWidth, true);
  ros::WallDuration(0.5).sleep();
  ros::spinOnce();
  for (const auto& s : got_.stats) EXPECT_LT(s->header.stamp, ros::Time(200.0));
  // A good frame after the bad ones is still matched; bgr8 and no ExposureInfo.
  publishFrame(ros::Time(201.0), "bgr8");
  ASSERT_TRUE(waitUntil([&] {
    return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(201.0);
  })) << "stereo_node stopped after bad frames";
  EXPECT_FALSE(got_.stats.back()->has_exposure);
  EXPECT_GT(got_.stats.back()->valid_fraction, 0.3);
  // The drops are counted per reason in disparity_stats (mono16: the
  // image; a right eye of another size and a NaN Tx: the camera_info).
  const auto& last = *got_.stats.back();
  ASSERT_EQ(last.drop_reasons.size(), last.drop_counts.size());
  std::map<std::string, uint64_t> drops;
  uint64_t sum = 0;
  for (size_t i = 0; i < last.drop_reasons.size(); ++i) {
    drops[last.drop_reasons[i]] = last.drop_counts[i];
    sum += last.drop_counts[i];
  }
  EXPECT_GE(drops["image"], 1u);
  EXPECT_GE(drops["camera_info"], 2u);
  EXPECT_EQ(last.frames_dropped, sum);
}

// A pair the camera tagged with its eyes apart is not matched (dropped as
// eyes_apart, counted in disparity_stats); one with shutter and gain apart
// is matched, its tag in its statistics.
TEST_F(StereoNodePipeline, FramesWithTheEyesApartAreDroppedAndCounted) {
  publishFrame(ros::Time(250.0), "mono8", 0, kWidth, false, true, false,
               hdr_stereo::ExposureInfo::TRANSITION_EYES_APART);
  ros::WallDuration(0.3).sleep();
  publishFrame(ros::Time(250.04), "mono8", 1, kWidth, false, true, false,
               hdr_stereo::ExposureInfo::TRANSITION_SHUTTER_GAIN_APART);
  ASSERT_TRUE(waitUntil([&] {
    return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(250.04);
  })) << "the pair with shutter and gain apart was not matched";
  for (const auto& s : got_.stats) EXPECT_NE(s->header.stamp, ros::Time(250.0));
  const auto& last = *got_.stats.back();
  EXPECT_EQ(last.exposure_transition, hdr_stereo::ExposureInfo::TRANSITION_SHUTTER_GAIN_APART);
  EXPECT_GT(last.valid_fraction, 0.3);
  uint64_t eyes_apart = 0;
  for (size_t i = 0; i < last.drop_reasons.size(); ++i) {
    if (last.drop_reasons[i] == "eyes_apart") eyes_apart = last.drop_counts.at(i);
  }
  EXPECT_EQ(eyes_apart, 1u);
}

// camera_info binning was ignored: the images, half the camera_info's size,
// were dropped as "differs from its camera_info" (and matched, the depth came
// from the unbinned focal length). Matched with the binned model, as
// image_geometry's. With ~rectify (stereo_node_rectify.test) a binned pair is
// refused instead: the rectification maps are made from the full-resolution
// K, D, R, P (doc: rectify binned images upstream); dropped as camera_info.
TEST_F(StereoNodePipeline, BinnedCameraInfoGivesTheBinnedModel) {
  if (ros::param::param<bool>("stereo/rectify", false)) {
    const auto cameraInfoDrops = [&] {
      const auto& last = *got_.stats.back();
      for (size_t i = 0; i < last.drop_reasons.size(); ++i) {
        if (last.drop_reasons[i] == "camera_info") return last.drop_counts.at(i);
      }
      return uint64_t{0};
    };
    publishFrame(ros::Time(299.0));
    ASSERT_TRUE(waitUntil([&] {
      return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(299.0);
    })) << "the unbinned pair before the binned one was not matched";
    const uint64_t before = cameraInfoDrops();
    ros::WallDuration(0.3).sleep();
    publishFrame(ros::Time(300.0), "mono8", -1, kWidth, false, true, true);
    ros::WallDuration(0.3).sleep();
    publishFrame(ros::Time(301.0));
    ASSERT_TRUE(waitUntil([&] {
      return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(301.0);
    })) << "the unbinned pair after the binned one was not matched";
    EXPECT_EQ(cameraInfoDrops(), before + 1) << "the binned pair was not refused with ~rectify";
    for (const auto& s : got_.stats) EXPECT_NE(s->header.stamp, ros::Time(300.0));
    return;
  }
  publishFrame(ros::Time(300.0), "mono8", -1, kWidth, false, true, true);
  ASSERT_TRUE(waitUntil([&] {
    return got_.disparity && got_.disparity->header.stamp == ros::Time(300.0);
  })) << "the binned pair was not matched";
  EXPECT_FLOAT_EQ(got_.disparity->f, static_cast<float>(model_.fx));
  EXPECT_FLOAT_EQ(got_.disparity->T, static_cast<float>(model_.baseline_m));
  EXPECT_EQ(got_.disparity->image.width, static_cast<uint32_t>(kWidth));
}

// NaN fields of exposure_info were copied into disparity_stats: refused, the
// frame matched as one without exposure_info.
TEST_F(StereoNodePipeline, NonFiniteExposureInfoIsRefused) {
  hdr_stereo::ExposureInfo info;
  info.header.stamp = ros::Time(400.0);
  info.mode = hdr_stereo::ExposureInfo::MODE_BRACKET;
  info.effective_setting = std::numeric_limits<double>::quiet_NaN();
  info.n_exposures = 2;
  exposure_pub_.publish(info);
  ros::WallDuration(0.05).sleep();
  publishFrame(ros::Time(400.0));
  ASSERT_TRUE(waitUntil([&] {
    return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(400.0);
  })) << "the frame was not matched";
  EXPECT_FALSE(got_.stats.back()->has_exposure);
  EXPECT_TRUE(std::isfinite(got_.stats.back()->exposure_setting));
}

// After a gap in one eye, the older incomplete pairs were once dropped
// without a log line. They are counted (`unpaired`) and logged.
TEST_F(StereoNodePipeline, CountsPairsLostToAGapInOneEye) {
  std::vector<std::string> errors;
  ros::Subscriber rosout =
      nh_.subscribe<rosgraph_msgs::Log>("/rosout", 50, [&](const rosgraph_msgs::LogConstPtr& log) {
        if (log->level == rosgraph_msgs::Log::ERROR) errors.push_back(log->msg);
      });
  for (int i = 0; i < 8; ++i) {  // no right image: no pair can form
    publishFrame(ros::Time(400.0 + 0.1 * i), "mono8", -1, kWidth, false, false);
    ros::WallDuration(0.1).sleep();
  }
  publishFrame(ros::Time(401.0));
  ros::WallDuration(0.3).sleep();
  publishFrame(ros::Time(402.0));
  ASSERT_TRUE(waitUntil(
      [&] { return !got_.stats.empty() && got_.stats.back()->header.stamp == ros::Time(402.0); }));
  const auto& last = *got_.stats.back();
  uint64_t unpaired = 0;
  for (size_t i = 0; i < last.drop_reasons.size(); ++i) {
    if (last.drop_reasons[i] == "unpaired") unpaired = last.drop_counts[i];
  }
  EXPECT_GE(unpaired, 1u);
  EXPECT_TRUE(waitUntil([&] {
    for (const auto& e : errors) {
      if (e.find("unpaired") != std::string::npos && e.find("right image") != std::string::npos) {
        return true;
      }
    }
    return false;
  })) << "no log line for the pairs lost to the gap";
}

TEST_F(StereoNodePipeline, WarnsWhenCameraInfoIsMissing) {
  std::vector<std::string> warnings;
  ros::Subscriber rosout =
      nh_.subscribe<rosgraph_msgs::Log>("/rosout", 50, [&](const rosgraph_msgs::LogConstPtr& log) {
        if (log->level == rosgraph_msgs::Log::WARN) warnings.push_back(log->msg);
      });
  // Images only, for longer than the node's sync_check_period (1 s in the launch file).
  for (int i = 0; i < 15; ++i) {
    const ros::Time stamp(300.0 + 0.1 * i);
    left_pub_.publish(toImage(left_, "mono8", stamp));
    right_pub_.publish(toImage(right_, "mono8", stamp));
    ros::spinOnce();
    ros::WallDuration(0.2).sleep();
  }
  EXPECT_TRUE(waitUntil([&] {
    for (const auto& w : warnings) {
      if (w.find("left camera_info 0") != std::string::npos) return true;
    }
    return false;
  })) << "no warning naming the missing camera_info";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_stereo_node_pipeline");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
