// A run's frame accounting (what counts as a dropped frame) and its summary
// file, which run_demo's report is built from.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "hdr_stereo/common/frame_accounting.h"
#include "hdr_stereo/eval/run_summary.h"

namespace hdr_stereo::eval {
namespace {

TEST(FrameAccounting, CountsEachStageAndDropsUpToTheEnd) {
  FrameAccounting accounting;
  for (int i = 0; i < 10; ++i) accounting.onPublished(0.04 * i);
  for (int i : {0, 1, 2, 4, 5, 6, 7, 8}) accounting.onMatched(0.04 * i);  // 3 and 9 lost
  for (int i : {0, 1, 2, 4, 6, 7}) accounting.onIntegrated(0.04 * i);     // 5 and 8 lost
  const FrameCounts all = accounting.countsUpTo(1.0);
  EXPECT_EQ(all.published, 10u);
  EXPECT_EQ(all.matched, 8u);
  EXPECT_EQ(all.integrated, 6u);
  EXPECT_EQ(all.dropped(), 4u);
  EXPECT_EQ(all.droppedByStereo(), 2u);
  EXPECT_EQ(all.droppedByMapper(), 2u);
  // Only frames stamped at or before the end count.
  const FrameCounts early = accounting.countsUpTo(0.12);
  EXPECT_EQ(early.published, 4u);
  EXPECT_EQ(early.matched, 3u);
  EXPECT_EQ(early.integrated, 3u);
}

TEST(FrameAccounting, AStageOutputImpliesItsInput) {
  // The camera's announcement of a frame can be missed (a late listener); the
  // frame was published all the same if it was matched or integrated.
  FrameAccounting accounting;
  accounting.onIntegrated(0.5);
  accounting.onMatched(0.6);
  const FrameCounts counts = accounting.countsUpTo(1.0);
  EXPECT_EQ(counts.published, 2u);
  EXPECT_EQ(counts.matched, 2u);
  EXPECT_EQ(counts.integrated, 1u);
}

TEST(FrameAccounting, DrainedOnlyWhenEveryStageIsPastTheEnd) {
  FrameAccounting accounting;
  accounting.onPublished(1.04);
  accounting.onMatched(1.0);
  accounting.onIntegrated(0.96);
  EXPECT_FALSE(accounting.drainedPast(1.0));
  accounting.onMatched(1.04);
  EXPECT_FALSE(accounting.drainedPast(1.0));  // the mapper may still have 1.0
  accounting.onIntegrated(1.04);
  EXPECT_TRUE(accounting.drainedPast(1.0));
}

TEST(RunSummary, RoundTripsThroughItsFile) {
  RunSummary s;
  s.scene = "shed_drive";
  s.mode = "bracket";
  s.limits = "paper";
  s.scene_time_s = 10.7;
  s.wall_time_s = 12.5;
  s.frames.published = 268;
  s.frames.matched = 260;
  s.frames.integrated = 255;
  s.mean_valid_fraction = 0.4321;
  s.limit_probes = 2;
  s.limit_min = 12.5;
  s.limit_max = 100;
  s.resolution_m = 0.25;
  s.occupied_voxels = 2704;
  s.compared_with_truth = true;
  s.precision = 0.89;
  s.recall = 0.86;
  s.map_path = "/tmp/map.bt";
  s.path = {{0, 0, 1.2}, {1.5, -0.25, 1.2}};
  const std::string path = testing::TempDir() + "/run_summary_test.yaml";
  writeRunSummary(s, path);
  const RunSummary r = readRunSummary(path);
  EXPECT_EQ(r.scene, s.scene);
  EXPECT_EQ(r.mode, s.mode);
  EXPECT_EQ(r.limits, "paper");
  EXPECT_EQ(runLabel(r), "bracket (paper)");
  EXPECT_DOUBLE_EQ(r.scene_time_s, s.scene_time_s);
  EXPECT_EQ(r.frames.published, 268u);
  EXPECT_EQ(r.frames.matched, 260u);
  EXPECT_EQ(r.frames.integrated, 255u);
  EXPECT_DOUBLE_EQ(r.mean_valid_fraction, s.mean_valid_fraction);
  EXPECT_EQ(r.limit_probes, 2u);
  EXPECT_EQ(r.occupied_voxels, 2704u);
  EXPECT_TRUE(r.compared_with_truth);
  EXPECT_DOUBLE_EQ(r.recall, 0.86);
  EXPECT_EQ(r.map_path, s.map_path);
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_DOUBLE_EQ(r.path[1].y(), -0.25);
  std::remove(path.c_str());
}

TEST(RunSummary, AFileWithoutLimitsReadsAsAModeWithoutThem) {
  // run.yaml written before `limits` was kept, or by a run that is no bracket.
  RunSummary s;
  s.scene = "shed_drive";
  s.mode = "auto";
  const std::string path = testing::TempDir() + "/run_summary_no_limits.yaml";
  writeRunSummary(s, path);
  std::ifstream in(path);
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.rfind("limits:", 0) != 0) text += line + "\n";
  }
  in.close();
  std::ofstream(path) << text;
  const RunSummary r = readRunSummary(path);
  EXPECT_EQ(r.mode, "auto");
  EXPECT_TRUE(r.limits.empty());
  EXPECT_EQ(runLabel(r), "auto");
  std::remove(path.c_str());
}

TEST(RunSummary, AMissingOrBrokenFileNamesItself) {
  const std::string path = testing::TempDir() + "/run_summary_broken.yaml";
  std::ofstream(path) << "scene: x\nmode: [unclosed\n";
  try {
    readRunSummary(path);
    FAIL() << "a broken summary was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(readRunSummary(path + ".absent"), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace hdr_stereo::eval
