// FeatureDelayLine: with SHUTTER 3 frames and GAIN 1 frame, the gain written
// two frames late makes every frame show one command's shutter and gain.
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "hdr_stereo/camera/feature_delay_line.h"

namespace hdr_stereo::camera {
namespace {

// What a camera with these delays shows at each frame, when `writes[k]` (if
// any) is written after frame k: each feature the newest write old enough.
std::vector<Exposure> shown(const std::map<int, Exposure>& writes, int frames, int shutter_delay,
                            int gain_delay, Exposure initial) {
  std::vector<Exposure> frames_shown;
  for (int f = 0; f < frames; ++f) {
    Exposure e = initial;
    for (const auto& [k, w] : writes) {
      if (k + shutter_delay <= f) e.shutter_s = w.shutter_s;
      if (k + gain_delay <= f) e.gain_db = w.gain_db;
    }
    frames_shown.push_back(e);
  }
  return frames_shown;
}

void checkAligned(int shutter_delay, int gain_delay) {
  FeatureDelayLine line;
  line.setDelays(shutter_delay, gain_delay);
  const Exposure initial{0.01, 0.0};
  std::map<int, Exposure> writes, commands;
  line.onFrame(initial);  // frame 0: the command in force from the start
  writes[-10] = initial;
  // A new command every frame for a while, then one held, then one more.
  for (int k = 1; k < 40; ++k) {
    std::optional<Exposure> command;
    if (k < 20 || k == 30) command = Exposure{0.001 * (k % 7 + 1), 0.5 * (k % 5)};
    if (command) commands[k] = *command;
    if (const auto w = line.onFrame(command)) writes[k] = *w;
  }
  const int later = std::max(shutter_delay, gain_delay);
  const auto frames = shown(writes, 45, shutter_delay, gain_delay, initial);
  Exposure in_force = initial;
  for (int f = later + 1; f < 45; ++f) {
    // The frame shows the command issued `later` frames before it, whole.
    if (commands.count(f - later)) in_force = commands[f - later];
    EXPECT_DOUBLE_EQ(frames[f].shutter_s, in_force.shutter_s) << "frame " << f;
    EXPECT_DOUBLE_EQ(frames[f].gain_db, in_force.gain_db) << "frame " << f;
  }
}

TEST(FeatureDelayLine, GainFasterThanShutterIsHeldBack) {
  checkAligned(3, 1);
}
TEST(FeatureDelayLine, ShutterFasterThanGainIsHeldBack) {
  checkAligned(1, 3);
}
TEST(FeatureDelayLine, EqualDelaysPassCommandsThrough) {
  checkAligned(2, 2);
  FeatureDelayLine line;
  line.setDelays(2, 2);
  EXPECT_FALSE(line.onFrame(std::nullopt));
  const auto w = line.onFrame(Exposure{0.002, 3.0});
  ASSERT_TRUE(w);
  EXPECT_DOUBLE_EQ(w->gain_db, 3.0);
  EXPECT_FALSE(line.onFrame(std::nullopt));  // nothing new to write
}

// Without the line the same commands leave frames with the features apart:
// the check above is not met by writing each command as it comes.
TEST(FeatureDelayLine, WritingCommandsAsTheyComeLeavesFeaturesApart) {
  std::map<int, Exposure> writes;
  for (int k = 1; k < 20; ++k) writes[k] = Exposure{0.001 * (k % 7 + 1), 0.5 * (k % 5)};
  const auto frames = shown(writes, 25, 3, 1, {0.01, 0.0});
  int apart = 0;
  for (int f = 4; f < 23; ++f) apart += frames[f].gain_db != writes[f - 3].gain_db;
  EXPECT_GT(apart, 10);
}

}  // namespace
}  // namespace hdr_stereo::camera
