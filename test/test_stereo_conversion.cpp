// stereo_node's message conversions, without a ROS master: DisparityImage fields
// as stereo_image_proc fills them, confidence encodings, the organised cloud,
// DisparityStats, image encodings and the Stereo.cfg mapping.
#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <utility>

#include "error_message.h"
#include "hdr_stereo/ros/camera_info_conversion.h"
#include "hdr_stereo/ros/exposure_feedback.h"
#include "hdr_stereo/ros/point_cloud_conversion.h"
#include "hdr_stereo/ros/stereo_config.h"
#include "hdr_stereo/ros/stereo_conversion.h"
#include "hdr_stereo/stereo/block_matcher.h"
#include "hdr_stereo/stereo/reprojection.h"

namespace {

float floatAt(const std::vector<uint8_t>& data, size_t offset) {
  float value;
  std::memcpy(&value, &data[offset], sizeof(value));
  return value;
}

TEST(DisparityImageMsg, FollowsStereoImageProcConventions) {
  const auto model = hdr_stereo::StereoCameraModel::reference(64, 48);
  hdr_stereo::stereo::MatcherParams params;
  params.window_size = 9;
  params.min_disparity = 2;
  params.num_disparities = 32;
  cv::Mat disparity(48, 64, CV_32FC1, cv::Scalar(std::nanf("")));
  disparity.at<float>(10, 40) = 12.5f;
  std_msgs::Header header;
  header.stamp = ros::Time(3.0);
  header.frame_id = "left_optical";
  const auto msg = hdr_stereo_ros::toDisparityImageMsg(disparity, model, params, header);
  EXPECT_EQ(msg.header.stamp, header.stamp);
  EXPECT_EQ(msg.image.header.frame_id, "left_optical");
  EXPECT_EQ(msg.image.encoding, sensor_msgs::image_encodings::TYPE_32FC1);
  EXPECT_EQ(msg.image.step, 64u * 4u);
  EXPECT_FLOAT_EQ(msg.f, static_cast<float>(model.fx));
  EXPECT_FLOAT_EQ(msg.T, static_cast<float>(model.baseline_m));
  EXPECT_FLOAT_EQ(msg.min_disparity, 2.0f);
  EXPECT_FLOAT_EQ(msg.max_disparity, 33.0f);
  EXPECT_FLOAT_EQ(msg.delta_d, 1.0f / 16.0f);
  // The window our matcher covers: rows half .. 48 - half; columns from the
  // border search's first (min + half - 1 + min_border_disparities = 2 + 4 - 1
  // + 16) to the last whose window fits (64 - half = 60, exclusive; a positive
  // min_disparity leaves the right border alone).
  EXPECT_EQ(msg.valid_window.x_offset, 21u);
  EXPECT_EQ(msg.valid_window.y_offset, 4u);
  EXPECT_EQ(msg.valid_window.width, 60u - 21u);
  EXPECT_EQ(msg.valid_window.height, 48u - 2u * 4u);
  EXPECT_FLOAT_EQ(floatAt(msg.image.data, 10 * msg.image.step + 40 * 4), 12.5f);
  // Invalid pixels lie below min_disparity.
  EXPECT_FLOAT_EQ(floatAt(msg.image.data, 0), 1.0f);
  params.subpixel = false;
  EXPECT_FLOAT_EQ(hdr_stereo_ros::toDisparityImageMsg(disparity, model, params, header).delta_d,
                  1.0f);
}

TEST(DisparityImageMsg, PrincipalPointOffsetIsSubtracted) {
  cv::Mat disparity = (cv::Mat_<float>(1, 2) << 10.0f, std::nanf(""));
  const cv::Mat corrected = hdr_stereo_ros::correctedDisparity(disparity, 2.5);
  EXPECT_FLOAT_EQ(corrected.at<float>(0, 0), 7.5f);
  EXPECT_TRUE(std::isnan(corrected.at<float>(0, 1)));
}

TEST(ConfidenceImage, EncodesAs32FOr16U) {
  cv::Mat confidence = (cv::Mat_<float>(1, 2) << 1234.4f, 70000.0f);
  std_msgs::Header header;
  const auto f = hdr_stereo_ros::toConfidenceImage(confidence, "32FC1", header);
  EXPECT_FLOAT_EQ(floatAt(f.data, 0), 1234.4f);
  const auto u = hdr_stereo_ros::toConfidenceImage(confidence, "16UC1", header);
  uint16_t values[2];
  std::memcpy(values, u.data.data(), sizeof(values));
  EXPECT_EQ(values[0], 1234);
  EXPECT_EQ(values[1], 65535);  // saturates (cannot happen for real confidences)
  EXPECT_THROW(hdr_stereo_ros::toConfidenceImage(confidence, "8UC1", header),
               std::invalid_argument);
}

// Every pixel the matcher makes valid lies in matchedWindow, and its first and
// last columns and rows are reached (a window one pixel too small or too large
// fails): a random texture shifted by 6 pixels, so that the border search finds
// the match from the window's first column.
TEST(MatchedWindow, HoldsEveryValidPixelAndReachesItsEdges) {
  cv::Mat right(60, 120, CV_8UC1);
  cv::RNG rng(7);
  rng.fill(right, cv::RNG::UNIFORM, 0, 256);
  constexpr int kShift = 6;
  cv::Mat left(right.size(), CV_8UC1, cv::Scalar(0));
  right.colRange(0, right.cols - kShift).copyTo(left.colRange(kShift, left.cols));
  rng.fill(left.colRange(0, kShift), cv::RNG::UNIFORM, 0, 256);
  for (const bool border_search : {true, false}) {
    hdr_stereo::stereo::MatcherParams params;
    params.window_size = 9;
    params.num_disparities = 48;
    params.min_border_disparities = 16;
    params.border_search = border_search;
    params.speckle_size = 0;
    hdr_stereo::stereo::BlockMatcher matcher(params);
    const auto result = matcher.compute(left, right);
    const cv::Rect window = hdr_stereo_ros::matchedWindow(params, left.size());
    SCOPED_TRACE(border_search ? "border search" : "no border search");
    EXPECT_EQ(window.x, border_search ? 4 + 16 - 1 : 47 + 4);
    int outside = 0;
    int first_column = 0, last_column = 0, first_row = 0, last_row = 0;
    for (int y = 0; y < left.rows; ++y) {
      for (int x = 0; x < left.cols; ++x) {
        if (std::isnan(result.disparity.at<float>(y, x))) continue;
        if (!window.contains(cv::Point(x, y))) ++outside;
        first_column += x == window.x;
        last_column += x == window.x + window.width - 1;
        first_row += y == window.y;
        last_row += y == window.y + window.height - 1;
      }
    }
    EXPECT_EQ(outside, 0);
    EXPECT_GT(first_column, 0);
    EXPECT_GT(last_column, 0);
    EXPECT_GT(first_row, 0);
    EXPECT_GT(last_row, 0);
  }
}

// stereo_image_proc's point_cloud2 layout, byte for byte (offsets 0 4 8 16,
// point_step 32, rgb packed 0x00gggggg), confidence only when asked, at 20.
TEST(PointCloud2, HasStereoImageProcLayoutAndConfidenceOnlyWhenAsked) {
  const auto model = hdr_stereo::StereoCameraModel::reference(8, 4);
  cv::Mat disparity(4, 8, CV_32FC1, cv::Scalar(std::nanf("")));
  disparity.at<float>(2, 5) = 4.0f;
  const cv::Mat points = hdr_stereo::stereo::reprojectTo3d(disparity, model);
  cv::Mat intensity(4, 8, CV_8UC1, cv::Scalar(77));
  intensity.at<uint8_t>(2, 5) = 0xA5;
  const cv::Mat confidence(4, 8, CV_32FC1, cv::Scalar(500.0f));
  const auto cloud =
      hdr_stereo_ros::toStereoPointCloud2(points, intensity, nullptr, std_msgs::Header());
  ASSERT_EQ(cloud.fields.size(), 4u);
  const char* names[] = {"x", "y", "z", "rgb"};
  const uint32_t offsets[] = {0, 4, 8, 16};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(cloud.fields[i].name, names[i]);
    EXPECT_EQ(cloud.fields[i].offset, offsets[i]);
    EXPECT_EQ(cloud.fields[i].datatype, sensor_msgs::PointField::FLOAT32);
    EXPECT_EQ(cloud.fields[i].count, 1u);
  }
  EXPECT_EQ(cloud.width, 8u);
  EXPECT_EQ(cloud.height, 4u);
  EXPECT_EQ(cloud.point_step, 32u);
  EXPECT_EQ(cloud.row_step, 8u * 32u);
  EXPECT_FALSE(cloud.is_dense);
  EXPECT_FALSE(cloud.is_bigendian);
  const size_t at = 2 * cloud.row_step + 5 * cloud.point_step;
  EXPECT_NEAR(floatAt(cloud.data, at + 8), model.depthFromDisparity(4.0), 1e-4);
  uint32_t rgb;
  std::memcpy(&rgb, &cloud.data[at + 16], sizeof(rgb));
  EXPECT_EQ(rgb, 0xA5A5A5u);
  // pcl::PointXYZRGB's byte order: b g r a.
  EXPECT_EQ(cloud.data[at + 16], 0xA5);
  EXPECT_EQ(cloud.data[at + 19], 0);
  EXPECT_TRUE(std::isnan(floatAt(cloud.data, 0)));

  const auto with =
      hdr_stereo_ros::toStereoPointCloud2(points, intensity, &confidence, std_msgs::Header());
  ASSERT_EQ(with.fields.size(), 5u);
  EXPECT_EQ(with.fields[4].name, "confidence");
  EXPECT_EQ(with.fields[4].offset, 20u);
  EXPECT_EQ(with.point_step, 32u);
  EXPECT_FLOAT_EQ(floatAt(with.data, at + 20), 500.0f);
  // The rest of the cloud is the same bytes.
  for (size_t i = 0; i < with.data.size(); i += with.point_step) {
    ASSERT_EQ(0, std::memcmp(&with.data[i], &cloud.data[i], 20));
  }
}

TEST(DisparityStatsMsg, CarriesTheExposureSettingWhenKnown) {
  hdr_stereo::stereo::DisparityStatistics stats;
  stats.valid_count = 5;
  stats.total_count = 10;
  stats.valid_fraction = 0.5;
  hdr_stereo::ExposureInfo exposure;
  exposure.effective_setting = 62.5;
  const auto with = hdr_stereo_ros::toDisparityStatsMsg(stats, std_msgs::Header(), &exposure);
  EXPECT_TRUE(with.has_exposure);
  EXPECT_DOUBLE_EQ(with.exposure_setting, 62.5);
  EXPECT_EQ(with.valid_count, 5u);
  const auto without = hdr_stereo_ros::toDisparityStatsMsg(stats, std_msgs::Header(), nullptr);
  EXPECT_FALSE(without.has_exposure);
}

TEST(ExposureFeedback, MergeTagFromExposureInfoKeepsTheOldMeaningByMode) {
  using hdr_stereo::ExposureInfo;
  using hdr_stereo::stereo::MergeTag;
  EXPECT_EQ(hdr_stereo_ros::mergeTagOf(nullptr).kind, MergeTag::Kind::kGroup);
  ExposureInfo info;  // merge = MERGE_BY_MODE, as from publishers before the field
  info.mode = ExposureInfo::MODE_BRACKET;
  info.cycle_index = 2;
  info.n_exposures = 5;
  MergeTag tag = hdr_stereo_ros::mergeTagOf(&info);
  EXPECT_EQ(tag.kind, MergeTag::Kind::kSet);
  EXPECT_EQ(tag.index, 2);
  EXPECT_EQ(tag.size, 5);
  info.mode = ExposureInfo::MODE_PROBE;
  EXPECT_EQ(hdr_stereo_ros::mergeTagOf(&info).kind, MergeTag::Kind::kNone);
  info.mode = ExposureInfo::MODE_FIXED;
  EXPECT_EQ(hdr_stereo_ros::mergeTagOf(&info).kind, MergeTag::Kind::kGroup);
  // Explicit: an adaptive probe frame, 6 of 8.
  info.mode = ExposureInfo::MODE_PROBE;
  info.merge = ExposureInfo::MERGE_SET;
  info.set_index = 6;
  info.set_size = 8;
  tag = hdr_stereo_ros::mergeTagOf(&info);
  EXPECT_EQ(tag.kind, MergeTag::Kind::kSet);
  EXPECT_EQ(tag.index, 6);
  EXPECT_EQ(tag.size, 8);
  info.set_index = 8;
  try {
    hdr_stereo_ros::mergeTagOf(&info);
    FAIL() << "set_index 8 of 8 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("set_index of set_size = 8 of 8"), std::string::npos)
        << e.what();
  }
}

TEST(ExposureFeedback, ValidMaskRoundTripsThroughDisparityStats) {
  hdr_stereo::stereo::DisparityImage image;
  image.disparity = cv::Mat(3, 5, CV_32FC1, cv::Scalar(std::nanf("")));
  image.disparity.at<float>(1, 2) = 4.0f;
  image.disparity.at<float>(2, 4) = 1.0f;
  const auto mask = hdr_stereo::stereo::validMaskOf(image);
  hdr_stereo::DisparityStats stats;
  std::string error;
  EXPECT_FALSE(hdr_stereo_ros::validMaskOf(stats, &error));
  EXPECT_TRUE(error.empty());
  hdr_stereo_ros::attachValidMask(mask, &stats);
  const auto back = hdr_stereo_ros::validMaskOf(stats, &error);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->count(), 2u);
  EXPECT_TRUE(back->test(2, 1));
  EXPECT_TRUE(back->test(4, 2));
  stats.valid_mask.pop_back();
  EXPECT_FALSE(hdr_stereo_ros::validMaskOf(stats, &error));
  EXPECT_NE(error.find("5x3"), std::string::npos) << error;
}

TEST(ToMono8, AcceptsGreyAndColourRejectsOthers) {
  sensor_msgs::Image image;
  image.width = 2;
  image.height = 1;
  image.encoding = "rgb8";
  image.step = 6;
  image.data = {255, 0, 0, 0, 0, 255};
  const cv::Mat grey = hdr_stereo_ros::toMono8(image);
  ASSERT_EQ(grey.type(), CV_8UC1);
  EXPECT_GT(grey.at<uint8_t>(0, 0), grey.at<uint8_t>(0, 1));  // red is brighter than blue
  image.encoding = "mono16";
  EXPECT_THROW(hdr_stereo_ros::toMono8(image), hdr_stereo_ros::ImageError);
  image.encoding = "mono8";
  image.data.resize(1);
  EXPECT_THROW(hdr_stereo_ros::toMono8(image), hdr_stereo_ros::ImageError);
}

// Once, width x 3 wrapped in 32 bits, so this passed the size check and
// OpenCV threw (cv::Exception, which stereo_node did not catch).
TEST(ToMono8, RejectsSizesWhoseProductsOverflow32Bits) {
  sensor_msgs::Image image;
  image.encoding = "rgb8";
  image.width = 1431655766;  // x 3 = 2^32 + 2
  image.height = 1;
  image.step = 2;
  image.data = {0, 0};
  EXPECT_THROW(hdr_stereo_ros::toMono8(image), hdr_stereo_ros::ImageError);
  // step x height beyond 2^32, and sides beyond cv::Mat's int.
  image.encoding = "mono8";
  image.width = 1;
  image.step = 65536;
  image.height = 65537;
  EXPECT_THROW(hdr_stereo_ros::toMono8(image), hdr_stereo_ros::ImageError);
  image.width = 3000000000u;
  image.height = 1;
  image.step = 3000000000u;
  EXPECT_THROW(hdr_stereo_ros::toMono8(image), hdr_stereo_ros::ImageError);
}

using hdr_stereo::test::errorOf;

// The messages say what is wrong and nothing else: a step smaller than a row
// said "does not fit its data".
TEST(ToMono8, EachSizeErrorSaysWhichRuleFailed) {
  sensor_msgs::Image image;
  image.encoding = "rgb8";
  image.width = 4;
  image.height = 2;
  image.step = 10;
  image.data.assign(24, 0);
  EXPECT_EQ(errorOf([&] { hdr_stereo_ros::toMono8(image); }),
            "image 4x2 rgb8: step 10 is smaller than width x 3 channel(s) = 12 bytes");
  image.step = 12;
  image.data.resize(20);
  EXPECT_EQ(errorOf([&] { hdr_stereo_ros::toMono8(image); }),
            "image 4x2 rgb8: step 12 x height 2 = 24 bytes do not fit its 20 bytes of data");
  image.width = 4294967295u;
  EXPECT_EQ(errorOf([&] { hdr_stereo_ros::toMono8(image); }),
            "image 4294967295x2 rgb8: each side must be in [1, 2147483647]");
}

sensor_msgs::CameraInfo referenceInfo(hdr_stereo_ros::Eye eye) {
  return hdr_stereo_ros::toCameraInfo(hdr_stereo::StereoCameraModel::reference(640, 480), eye,
                                      "optical");
}

// Binning and ROI were ignored: depth from the unbinned focal length. Now the
// model is that of the published images, as image_geometry makes it.
TEST(CameraInfo, BinningAndRoiGiveTheModelOfThePublishedImages) {
  using hdr_stereo_ros::Eye;
  auto left = referenceInfo(Eye::kLeft), right = referenceInfo(Eye::kRight);
  const auto full = hdr_stereo_ros::fromCameraInfo(left, right);
  for (auto* info : {&left, &right}) {
    info->binning_x = info->binning_y = 2;
    info->roi.x_offset = 40;
    info->roi.y_offset = 20;
    info->roi.width = 320;
    info->roi.height = 240;
  }
  const auto binned = hdr_stereo_ros::fromCameraInfo(left, right);
  EXPECT_EQ(binned.width, 160);
  EXPECT_EQ(binned.height, 120);
  EXPECT_DOUBLE_EQ(binned.fx, full.fx / 2);
  EXPECT_DOUBLE_EQ(binned.fy, full.fy / 2);
  EXPECT_DOUBLE_EQ(binned.cx, (full.cx - 40) / 2);
  EXPECT_DOUBLE_EQ(binned.cy, (full.cy - 20) / 2);
  EXPECT_DOUBLE_EQ(binned.baseline_m, full.baseline_m);
  // The same disparity in binned pixels is half the full one: the same depth.
  EXPECT_DOUBLE_EQ(binned.fx * binned.baseline_m / 10.0, full.fx * full.baseline_m / 20.0);
  EXPECT_EQ(hdr_stereo_ros::imageSizeOf(left), std::make_pair(160u, 120u));
  // ~rectify does not take them: refused naming the field.
  EXPECT_NE(errorOf([&] { hdr_stereo_ros::toEyeCalibration(left); }).find("binning_x = 2"),
            std::string::npos);
  left.binning_x = left.binning_y = 1;
  EXPECT_NE(
      errorOf([&] { hdr_stereo_ros::toEyeCalibration(left); }).find("camera_info roi 320x240"),
      std::string::npos);
  EXPECT_NE(
      errorOf([&] { hdr_stereo_ros::fromCameraInfo(left, right); }).find("left binning is 1x1"),
      std::string::npos);
  left.binning_x = left.binning_y = 2;
  left.roi.width = 640;  // beyond the image from x 40
  EXPECT_NE(errorOf([&] {
              hdr_stereo_ros::fromCameraInfo(left, right);
            }).find("left roi 640x240 at 40, 20 does not lie within its 640x480"),
            std::string::npos);
}

// Sizes were printed signed ("image size -1x240") with an unrelated baseline
// suffix.
TEST(CameraInfo, SizeErrorsAreUnsignedAndSayNothingElse) {
  using hdr_stereo_ros::Eye;
  auto left = referenceInfo(Eye::kLeft), right = referenceInfo(Eye::kRight);
  left.width = right.width = 4294967295u;
  const std::string error = errorOf([&] { hdr_stereo_ros::fromCameraInfo(left, right); });
  EXPECT_EQ(error,
            "inconsistent stereo camera_info: left is 4294967295x480 (each side must be in [1, "
            "2147483647])");
  left = referenceInfo(Eye::kLeft);
  right = referenceInfo(Eye::kRight);
  right.P[3] = 0.0;  // no baseline: the suffix says where it comes from
  EXPECT_NE(errorOf([&] {
              hdr_stereo_ros::fromCameraInfo(left, right);
            }).find("(baseline from right P[3] = -fx * baseline)"),
            std::string::npos);
}

// A finite but absurd focal length put z = inf in points2.
TEST(Reprojection, NoPointIsEverInfinite) {
  auto model = hdr_stereo::StereoCameraModel::reference(8, 4);
  model.fx = model.fy = 1e300;
  cv::Mat disparity(4, 8, CV_32FC1, cv::Scalar(0.5f));
  disparity.at<float>(0, 0) = 1e-30f;
  const cv::Mat points = hdr_stereo::stereo::reprojectTo3d(disparity, model);
  for (int v = 0; v < points.rows; ++v) {
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      EXPECT_FALSE(std::isinf(p[0]) || std::isinf(p[1]) || std::isinf(p[2])) << u << "," << v;
      EXPECT_TRUE(std::isnan(p[2])) << u << "," << v;  // no float holds this depth
    }
  }
}

// NaN fields of exposure_info were copied into disparity_stats.
TEST(ExposureFeedback, NonFiniteOrOutOfRangeExposureInfoIsNamed) {
  hdr_stereo::ExposureInfo info;
  info.effective_setting = 40.0;
  info.commanded_setting = 40.0;
  info.limit_max = 100.0;
  EXPECT_EQ(hdr_stereo_ros::exposureInfoError(info), "");
  info.effective_setting = std::nan("");
  EXPECT_EQ(hdr_stereo_ros::exposureInfoError(info), "effective_setting = nan is outside [0, 100]");
  info.effective_setting = 40.0;
  info.shutter_s = INFINITY;
  EXPECT_EQ(hdr_stereo_ros::exposureInfoError(info), "shutter_s = inf is not finite");
  info.shutter_s = 0.01;
  info.limit_min = -3.0;
  EXPECT_EQ(hdr_stereo_ros::exposureInfoError(info), "limit_min = -3 is outside [0, 100]");
}

TEST(StereoConfig, SanitizesAndMapsOntoMatcherParams) {
  auto config = hdr_stereo::StereoConfig::__getDefault__();
  config.correlation_window_size = 20;
  config.disparity_range = 70;
  config.prefilter_cap = 63;
  EXPECT_FALSE(hdr_stereo_ros::sanitizeStereoConfig(config).empty());
  const auto params = hdr_stereo_ros::toMatcherParams(config, 1);
  EXPECT_EQ(params.window_size, 21);
  EXPECT_EQ(params.num_disparities, 64);
  EXPECT_TRUE(params.validate().empty()) << params.validate();
  // The cfg defaults are the core's defaults.
  const auto defaults =
      hdr_stereo_ros::toMatcherParams(hdr_stereo::StereoConfig::__getDefault__(), 0);
  const hdr_stereo::stereo::MatcherParams core;
  EXPECT_EQ(defaults.window_size, core.window_size);
  EXPECT_EQ(defaults.num_disparities, core.num_disparities);
  EXPECT_EQ(defaults.left_right_check, core.left_right_check);
  EXPECT_EQ(defaults.border_search, core.border_search);
  EXPECT_EQ(defaults.drop_narrow_runs, core.drop_narrow_runs);
  EXPECT_DOUBLE_EQ(defaults.speckle_range, core.speckle_range);
  EXPECT_DOUBLE_EQ(defaults.uniqueness_ratio, core.uniqueness_ratio);
  EXPECT_EQ(defaults.black_level, core.black_level);
  EXPECT_EQ(defaults.saturation_level, core.saturation_level);
}

}  // namespace
