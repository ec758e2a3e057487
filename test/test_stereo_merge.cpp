// The static merge: per pixel the disparity of the highest-confidence source.
#include <gtest/gtest.h>

#include <cmath>

#include "hdr_stereo/stereo/disparity_merge.h"

namespace hdr_stereo::stereo {
namespace {

DisparityImage source(float disparity, float confidence) {
  DisparityImage image;
  image.disparity = cv::Mat(4, 6, CV_32FC1, cv::Scalar(disparity));
  image.confidence = cv::Mat(4, 6, CV_32FC1, cv::Scalar(confidence));
  return image;
}

TEST(DisparityMerge, PicksTheHighestConfidenceSourcePerPixel) {
  std::vector<DisparityImage> sources = {source(10, 100), source(20, 300), source(30, 200)};
  // Pixel (0,0): the third source is best there.
  sources[2].confidence.at<float>(0, 0) = 900;
  // Pixel (1,1): the most confident source has no valid match; the next one wins.
  sources[1].disparity.at<float>(1, 1) = std::nanf("");
  // Pixel (2,2): no source matched.
  for (auto& s : sources) s.disparity.at<float>(2, 2) = std::nanf("");

  const DisparityImage merged = mergeByConfidence(sources);
  EXPECT_EQ(merged.disparity.at<float>(0, 0), 30.0f);
  EXPECT_EQ(merged.confidence.at<float>(0, 0), 900.0f);
  EXPECT_EQ(merged.disparity.at<float>(1, 1), 30.0f);
  EXPECT_EQ(merged.confidence.at<float>(1, 1), 200.0f);
  EXPECT_TRUE(std::isnan(merged.disparity.at<float>(2, 2)));
  EXPECT_EQ(merged.confidence.at<float>(2, 2), 300.0f);
  EXPECT_EQ(merged.disparity.at<float>(3, 5), 20.0f);

  // The order of the sources does not matter.
  std::vector<DisparityImage> reversed(sources.rbegin(), sources.rend());
  const DisparityImage again = mergeByConfidence(reversed);
  EXPECT_EQ(again.disparity.at<float>(0, 0), 30.0f);
  EXPECT_EQ(again.disparity.at<float>(1, 1), 30.0f);
  EXPECT_EQ(again.disparity.at<float>(3, 5), 20.0f);
}

TEST(DisparityMerge, RejectsMismatchedSourcesAndCanBeReset) {
  DisparityMerger merger;
  merger.add(source(1, 1));
  DisparityImage other;
  other.disparity = cv::Mat(5, 6, CV_32FC1, cv::Scalar(1));
  other.confidence = cv::Mat(5, 6, CV_32FC1, cv::Scalar(1));
  EXPECT_THROW(merger.add(other), std::invalid_argument);
  EXPECT_EQ(merger.sourceCount(), 1);
  merger.reset();
  EXPECT_EQ(merger.sourceCount(), 0);
  merger.add(other);
  EXPECT_EQ(merger.merged().disparity.rows, 5);
  EXPECT_THROW(mergeByConfidence({}), std::invalid_argument);
}

TEST(CycleMerger, MergesEachCompletedExposureCycle) {
  CycleMerger merger(3);
  // A cycle of 3 tagged frames: the merge comes with the last one.
  EXPECT_FALSE(merger.add(source(1, 10), 0, 3));
  EXPECT_FALSE(merger.add(source(2, 30), 1, 3));
  EXPECT_TRUE(merger.add(source(3, 20), 2, 3));
  EXPECT_EQ(merger.mergedFrames(), 3);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 2.0f);
  // The ramp turns (2 1 0): the way down is a full set too.
  EXPECT_FALSE(merger.add(source(4, 1), 2, 3));
  EXPECT_FALSE(merger.add(source(5, 7), 1, 3));
  EXPECT_TRUE(merger.add(source(6, 3), 0, 3));
  EXPECT_EQ(merger.mergedFrames(), 3);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 5.0f);
  // A lost frame: 0, (1 lost), 2, then 2 again starts a new set; the partial one is dropped.
  EXPECT_FALSE(merger.add(source(9, 99), 0, 3));
  EXPECT_FALSE(merger.add(source(9, 98), 2, 3));
  EXPECT_FALSE(merger.add(source(4, 5), 2, 3));
  EXPECT_FALSE(merger.add(source(5, 6), 1, 3));
  EXPECT_TRUE(merger.add(source(6, 4), 0, 3));
  EXPECT_EQ(merger.mergedFrames(), 3);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 5.0f);
  // Untagged frames: groups of frames_per_merge.
  EXPECT_FALSE(merger.add(source(7, 1), 0, 0));
  EXPECT_FALSE(merger.add(source(8, 3), 0, 0));
  EXPECT_TRUE(merger.add(source(9, 2), 0, 0));
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 8.0f);
}

// A set member taken mid-transition holds its place without its data: the
// set completes without it, from the frames it has; a set of lost places only
// merges nothing. Without the lost place the set never completes.
TEST(CycleMerger, ALostPlaceCompletesTheSetWithoutIt) {
  CycleMerger merger(5);
  EXPECT_FALSE(merger.add(source(1, 10), MergeTag::set(0, 3)));
  EXPECT_FALSE(merger.add(source(2, 30), MergeTag::lost(1, 3)));  // its data is not taken
  EXPECT_TRUE(merger.add(source(3, 20), MergeTag::set(2, 3)));
  EXPECT_EQ(merger.mergedFrames(), 3);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 3.0f);
  EXPECT_FALSE(merger.lose(MergeTag::lost(0, 2)));
  EXPECT_FALSE(merger.lose(MergeTag::lost(1, 2)));  // nothing to merge
  EXPECT_FALSE(merger.add(source(4, 5), MergeTag::set(0, 2)));
  EXPECT_TRUE(merger.lose(MergeTag::lost(1, 2)));
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 4.0f);
  EXPECT_THROW(merger.lose(MergeTag::lost(2, 2)), std::invalid_argument);
  CycleMerger without(5);
  EXPECT_FALSE(without.add(source(1, 10), MergeTag::set(0, 3)));
  EXPECT_FALSE(without.add(source(2, 30), MergeTag::none()));
  EXPECT_FALSE(without.add(source(3, 20), MergeTag::set(2, 3)));
}

// The one merge rule stereo_node and the experiments share: by the merge tag
// the camera's scheduler gives each frame.
TEST(CycleMerger, MergesByTheFramesMergeTag) {
  CycleMerger merger(2);
  // An adaptive probe's 3 frames are a set of their own, then the cycle's 2.
  EXPECT_FALSE(merger.add(source(1, 10), MergeTag::set(0, 3)));
  EXPECT_FALSE(merger.add(source(2, 30), MergeTag::set(1, 3)));
  // The paper's probe frames are not merged, and do not break a set.
  EXPECT_FALSE(merger.add(source(7, 99), MergeTag::none()));
  EXPECT_TRUE(merger.add(source(3, 20), MergeTag::set(2, 3)));
  EXPECT_EQ(merger.mergedFrames(), 3);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 2.0f);
  EXPECT_FALSE(merger.add(source(4, 1), MergeTag::set(0, 2)));
  EXPECT_TRUE(merger.add(source(5, 2), MergeTag::set(1, 2)));
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 5.0f);
  // Auto and fixed frames: groups of frames_per_merge.
  EXPECT_FALSE(merger.add(source(6, 1), MergeTag::group()));
  EXPECT_TRUE(merger.add(source(8, 3), MergeTag::group()));
  EXPECT_EQ(merger.mergedFrames(), 2);
  EXPECT_EQ(merger.merged().disparity.at<float>(0, 0), 8.0f);
  // A set tag out of range is refused, not merged as a group.
  EXPECT_THROW(merger.add(source(1, 1), MergeTag::set(3, 3)), std::invalid_argument);
  EXPECT_THROW(merger.add(source(1, 1), MergeTag::set(0, 65)), std::invalid_argument);
}

}  // namespace
}  // namespace hdr_stereo::stereo
