// camera_node with the sim backend and injected camera faults (~fault_*):
// dropped frames, a stalled stream, a disconnect and reconnect, exposure
// commands not taken. The real node runs; this test reads its images,
// exposure_info and /diagnostics. Timing is checked on the frames' stamps
// (scene time, the same on any machine), never on wall-clock thresholds; the
// wall clock only bounds how long the test waits.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <hdr_stereo/ExposureInfo.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "child_process.h"
#include "ros_wait.h"

namespace {

std::string value(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key) {
  for (const auto& entry : status.values) {
    if (entry.key == key) return entry.value;
  }
  return "";
}

long count(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key) {
  const std::string text = value(status, key);
  return text.empty() ? -1 : std::stol(text);
}

struct Frame {
  double stamp;
  double mean;
};

// What the test saw of camera_node.
struct Observed {
  std::vector<Frame> frames;
  std::map<double, hdr_stereo::ExposureInfo> exposure;    // by stamp
  std::vector<diagnostic_msgs::DiagnosticStatus> camera;  // "camera" statuses, in order
};

class CameraNodeFaults : public testing::Test {
 protected:
  CameraNodeFaults() : pnh_("~") {
    images_ = nh_.subscribe<sensor_msgs::Image>(
        "left/image_raw", 1000, [this](const sensor_msgs::Image::ConstPtr& m) {
          double sum = 0.0;
          for (uint8_t v : m->data) sum += v;
          seen_.frames.push_back(
              {m->header.stamp.toSec(), m->data.empty() ? 0.0 : sum / m->data.size()});
        });
    exposure_ = nh_.subscribe<hdr_stereo::ExposureInfo>(
        "exposure_info", 1000, [this](const hdr_stereo::ExposureInfo::ConstPtr& m) {
          seen_.exposure[m->header.stamp.toSec()] = *m;
        });
    diagnostics_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 1000, [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& array) {
          for (const auto& status : array->status) {
            if (status.name.find("camera") != std::string::npos &&
                !value(status, "failed grabs").empty()) {
              seen_.camera.push_back(status);
            }
          }
        });
  }

  // Spins until `done` or the wall-clock bound (only a bound, for a loaded machine).
  void spinUntil(const std::function<bool()>& done, double bound_s = 90.0) {
    hdr_stereo::test::spinUntil(done, bound_s);
  }

  // The first "camera" status after index `from` satisfying `match`, or null.
  const diagnostic_msgs::DiagnosticStatus* findStatus(
      size_t from, const std::function<bool(const diagnostic_msgs::DiagnosticStatus&)>& match,
      size_t* at = nullptr) const {
    for (size_t i = from; i < seen_.camera.size(); ++i) {
      if (match(seen_.camera[i])) {
        if (at) *at = i;
        return &seen_.camera[i];
      }
    }
    return nullptr;
  }

  // The longest gap between consecutive frames' stamps, and the stamp after it.
  double longestGap(double* after = nullptr) const {
    double longest = 0.0;
    for (size_t i = 1; i < seen_.frames.size(); ++i) {
      const double gap = seen_.frames[i].stamp - seen_.frames[i - 1].stamp;
      if (gap > longest) {
        longest = gap;
        if (after) *after = seen_.frames[i].stamp;
      }
    }
    return longest;
  }

  // A stall or a disconnect: ERROR while it lasts naming it, then OK saying it
  // recovered, one run of failed grabs, and frames again.
  void expectOutageAndRecovery(const std::string& error_text, const std::string& cause_text,
                               double outage_s, double bound_s) {
    size_t error_at = 0;
    auto error = [&](const diagnostic_msgs::DiagnosticStatus& s) {
      return s.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
             s.message.find(error_text) != std::string::npos;
    };
    auto recovered = [&](const diagnostic_msgs::DiagnosticStatus& s) {
      return s.level == diagnostic_msgs::DiagnosticStatus::OK && count(s, "reopens") >= 1 &&
             s.message.find("recovered after") != std::string::npos;
    };
    size_t frames_at_recovery = 0;
    spinUntil([&] {
      size_t at = 0;
      if (!findStatus(0, error, &error_at) || !findStatus(error_at, recovered, &at)) return false;
      if (frames_at_recovery == 0) frames_at_recovery = seen_.frames.size();
      return seen_.frames.size() >= frames_at_recovery + 25;
    });
    const auto* first_error = findStatus(0, error, &error_at);
    ASSERT_TRUE(first_error) << "no ERROR diagnostic saying: " << error_text;
    std::cout << "during: " << first_error->message << "\n";
    size_t ok_at = 0;
    const auto* ok = findStatus(error_at, recovered, &ok_at);
    ASSERT_TRUE(ok) << "no OK diagnostic after the recovery";
    std::cout << "after: " << ok->message << "\n";
    EXPECT_NE(ok->message.find(cause_text), std::string::npos) << ok->message;
    EXPECT_NE(value(*ok, "last reopen cause").find(cause_text), std::string::npos);
    EXPECT_EQ(count(*ok, "stalls (runs of failed grabs)"), 1);
    EXPECT_GE(count(*ok, "failed grabs"), 3);  // max_consecutive_failures
    EXPECT_EQ(count(*ok, "exposure commands not taken (sent again)"), 0);
    EXPECT_GT(seen_.frames.size(), frames_at_recovery + 20) << "frames did not come back";
    // The gap in scene time: the outage and at most what the recovery adds.
    double after = 0.0;
    const double gap = longestGap(&after);
    std::cout << "longest gap between frame stamps " << gap << " s (outage " << outage_s
              << " s, bound " << bound_s << " s)\n";
    EXPECT_GE(gap, outage_s - 1e-6);
    EXPECT_LE(gap, bound_s);
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  Observed seen_;
  ros::Subscriber images_, exposure_, diagnostics_;
};

TEST_F(CameraNodeFaults, DroppedFramesAreCountedAndPublishingGoesOn) {
  std::vector<int> dropped;
  pnh_.getParam("dropped", dropped);
  ASSERT_FALSE(dropped.empty());
  // On /clock (scene time from clock_start): a frame's number is its stamp's.
  const double period = 1.0 / pnh_.param("frame_rate", 25.0);
  const double clock_start = pnh_.param("clock_start", 1.0);
  auto number = [&](const Frame& f) { return std::lround((f.stamp - clock_start) / period); };
  const long last = *std::max_element(dropped.begin(), dropped.end());
  spinUntil([&] { return !seen_.frames.empty() && number(seen_.frames.back()) > last + 30; });
  ASSERT_FALSE(seen_.frames.empty());
  ASSERT_LT(number(seen_.frames.front()), dropped.front())
      << "listening started after the first drop";
  std::set<long> numbers;
  for (const auto& f : seen_.frames) {
    // Stamps are whole frame periods apart: a lost frame is a gap, not a shift.
    EXPECT_NEAR(f.stamp - clock_start, number(f) * period, 1e-3);
    numbers.insert(number(f));
  }
  for (int k : dropped) EXPECT_EQ(numbers.count(k), 0u) << "frame " << k << " was published";
  long missing = 0;
  for (long k = number(seen_.frames.front()); k <= number(seen_.frames.back()); ++k) {
    missing += numbers.count(k) ? 0 : 1;
  }
  const long span = number(seen_.frames.back()) - number(seen_.frames.front()) + 1;
  std::cout << missing << " of " << span << " frames missing in what was received\n";
  // Diagnostics: WARN while frames go missing, with the count, no failed grab.
  spinUntil([&] {
    return findStatus(0, [](const auto& s) {
      return s.level == diagnostic_msgs::DiagnosticStatus::WARN &&
             s.message.find("frame(s) missing") != std::string::npos;
    });
  });
  EXPECT_TRUE(findStatus(0, [](const auto& s) {
    return s.level == diagnostic_msgs::DiagnosticStatus::WARN &&
           s.message.find("frame(s) missing") != std::string::npos;
  })) << "no WARN naming missing frames";
  ASSERT_FALSE(seen_.camera.empty());
  const auto& status = seen_.camera.back();
  std::cout << "frames missing " << value(status, "frames missing (gaps in the frame numbers)")
            << ", injected " << value(status, "injected: dropped frames") << "\n";
  EXPECT_GE(count(status, "injected: dropped frames"), static_cast<long>(dropped.size()));
  EXPECT_EQ(count(status, "frames missing (gaps in the frame numbers)"),
            count(status, "injected: dropped frames"));
  EXPECT_EQ(count(status, "failed grabs"), 0);
  EXPECT_EQ(count(status, "exposure commands not taken (sent again)"), 0);
  EXPECT_NE(status.level, diagnostic_msgs::DiagnosticStatus::ERROR);
}

TEST_F(CameraNodeFaults, AStalledStreamTimesOutIsReopenedAndSaysSo) {
  const double duration = pnh_.param("stall_duration", 1.5);
  const double period = 1.0 / pnh_.param("frame_rate", 25.0);
  const double timeout = 3 * period;  // two periods and the longest shutter (one period)
  // Each failed grab waits the capture timeout; the frame after the stall is
  // the first a timeout step reaches.
  expectOutageAndRecovery("no frame within", "injected stall", duration,
                          duration + timeout + 2 * period);
  // Said when the camera is closed after max_consecutive_failures timeouts.
  const auto* closing = findStatus(0, [](const auto& s) {
    return s.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
           s.message.find("camera lost, reconnecting: sim camera: no frame within") !=
               std::string::npos &&
           s.message.find("closing the camera to reopen it") != std::string::npos;
  });
  ASSERT_TRUE(closing) << "no ERROR saying the camera is closed to be reopened";
  std::cout << "closing: " << closing->message << "\n";
}

TEST_F(CameraNodeFaults, ADisconnectedCameraIsReconnectedWhenItComesBack) {
  const double duration = pnh_.param("disconnect_duration", 2.0);
  const double period = 1.0 / pnh_.param("frame_rate", 25.0);
  const double retry = pnh_.param("retry_period", 0.5);
  const int failures = pnh_.param("max_consecutive_failures", 3);
  spinUntil([&] {
    return findStatus(0, [](const auto& s) {
      return s.level == diagnostic_msgs::DiagnosticStatus::ERROR &&
             s.message.find("camera lost, reconnecting") != std::string::npos &&
             s.message.find("not found on the bus") != std::string::npos;
    });
  });
  const auto* reconnecting = findStatus(0, [](const auto& s) {
    return s.message.find("camera lost, reconnecting") != std::string::npos &&
           s.message.find("not found on the bus") != std::string::npos;
  });
  ASSERT_TRUE(reconnecting) << "no ERROR saying the camera is lost and being reconnected";
  std::cout << "reconnecting: " << reconnecting->message << "\n";
  EXPECT_NE(reconnecting->message.find("retrying every"), std::string::npos);
  // Open attempts every retry period after max_consecutive_failures captures.
  expectOutageAndRecovery("left the bus", "left the bus", duration,
                          duration + failures * period + retry + 2 * period);
}

TEST_F(CameraNodeFaults, FramesAreLabelledWithTheExposureTheyReallyHad) {
  const int wanted = pnh_.param("frames", 150);
  spinUntil([&] { return seen_.frames.size() >= static_cast<size_t>(wanted); });
  ASSERT_GE(seen_.frames.size(), static_cast<size_t>(wanted));
  spinUntil([&] { return seen_.exposure.size() >= seen_.frames.size(); }, 10.0);
  // The scene and the camera are still: frames labelled with one setting have
  // one brightness (the sensor's noise aside), whichever command they followed.
  std::map<long, std::vector<double>> by_label;  // setting x 100 -> frame means
  ASSERT_FALSE(seen_.exposure.empty());
  const double first_info = seen_.exposure.begin()->first;
  for (const auto& f : seen_.frames) {
    if (f.stamp < first_info) continue;  // before exposure_info was connected
    const auto it = seen_.exposure.find(f.stamp);
    ASSERT_NE(it, seen_.exposure.end()) << "no exposure_info for frame at " << f.stamp;
    by_label[std::lround(it->second.effective_setting * 100.0)].push_back(f.mean);
  }
  int groups = 0;
  for (const auto& [label, means] : by_label) {
    const auto [lo, hi] = std::minmax_element(means.begin(), means.end());
    std::cout << "setting " << label / 100.0 << ": " << means.size() << " frames, mean grey " << *lo
              << " .. " << *hi << "\n";
    if (means.size() >= 2) ++groups;
    EXPECT_LE(*hi - *lo, 2.0) << "frames labelled " << label / 100.0
                              << " differ in brightness: some were exposed at another setting";
  }
  EXPECT_GE(groups, 4);
  spinUntil(
      [&] {
        return !seen_.camera.empty() &&
               count(seen_.camera.back(), "exposure commands not taken (sent again)") >= 1;
      },
      10.0);
  ASSERT_FALSE(seen_.camera.empty());
  const auto& status = seen_.camera.back();
  std::cout << "injected " << value(status, "injected: failed exposure commands") << ", detected "
            << value(status, "exposure commands not taken (sent again)") << ", frames relabelled "
            << value(status, "frames not at their commanded exposure (relabelled)") << "\n";
  EXPECT_GE(count(status, "injected: failed exposure commands"), 1);
  EXPECT_GE(count(status, "exposure commands not taken (sent again)"), 1);
  EXPECT_LE(count(status, "exposure commands not taken (sent again)"),
            count(status, "injected: failed exposure commands"));
  EXPECT_GE(count(status, "frames not at their commanded exposure (relabelled)"), 1);
  EXPECT_EQ(count(status, "failed grabs"), 0);
}

// Runs camera_node to its end (at most 30 s) with the given arguments; its
// exit code and output.
int runCameraNode(const std::string& arguments, std::string* output) {
  const auto [status, text] =
      hdr_stereo::test::runCaptured("timeout 30 " HDR_STEREO_CAMERA_NODE " " + arguments);
  *output += text;
  return status;
}

TEST(CameraNodeFaultParameters, BadValuesAreRefusedWithNameValueAndRange) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"_fault_drop_probability:=2.0", {"~fault_drop_probability = 2", "[0, 0.9]"}},
      {"_fault_drop_probability:=abc", {"~fault_drop_probability = 'abc'", "a string"}},
      {"_fault_stall_at:=3.0", {"~fault_stall_at = 3", "needs fault_stall_duration > 0"}},
      {"_fault_disconnect_at:=1.0 _fault_disconnect_duration:=700",
       {"~fault_disconnect_duration = 700", "[0, 600] s"}},
      {"_fault_drop_frames:=abc", {"~fault_drop_frames must be a list of frame numbers"}},
      {"_fault_drop_frames:=[3,-1]", {"~fault_drop_frames must be a list of frame numbers"}},
      {"_fault_fail_exposure_fraction:=0.95", {"~fault_fail_exposure_fraction = 0.95", "[0, 0.9]"}},
      {"_fault_stall_at:=1.0 _fault_stall_duration:=1.0 _max_consecutive_failures:=0",
       {"~max_consecutive_failures = 0", "[1, 1000]"}},
      {"_fault_stall_at:=1.0 _fault_stall_duration:=1.0 _retry_period:=0.01",
       {"~retry_period = 0.01", "[0.1, 60] s"}},
  };
  ros::NodeHandle nh;
  for (const auto& [arguments, expected] : cases) {
    nh.deleteParam("/bad_camera");
    std::string output;
    EXPECT_EQ(runCameraNode("__name:=bad_camera " + arguments, &output), 1) << arguments << "\n"
                                                                            << output;
    EXPECT_NE(output.find("FATAL"), std::string::npos) << arguments << "\n" << output;
    for (const auto& part : expected) {
      EXPECT_NE(output.find(part), std::string::npos) << arguments << ": no '" << part << "' in\n"
                                                      << output;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_faults");
  return RUN_ALL_TESTS();
}
