// The closed loop on the simulator: corner_lamp with the
// lamp switching on at lamp_on and off at lamp_off (scene time). With ~limits
// paper, the probed limits must move to brighter-scene settings (lower E)
// within two probe periods after the lamp turns on, and back within two after
// it turns off. With ~limits adaptive, the cycle's settings must do
// the same within ~recovery_bound of each switch (a probe on the drop of N,
// not the period), and the settings chosen with the lamp on must cover more
// than any one probe setting sees. Writes the limits and N over time as a PNG
// plot and a CSV.
#include <gtest/gtest.h>
#include <hdr_stereo/DisparityStats.h>
#include <hdr_stereo/ExposureInfo.h>
#include <hdr_stereo/ExposureLimits.h>
#include <ros/ros.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "ros_wait.h"

namespace {

struct LimitsAt {
  double t;  // scene time [s]
  hdr_stereo::ExposureLimits limits;
};

struct Record {
  std::vector<LimitsAt> limits;
  std::map<double, uint32_t> n;                         // scene time -> N
  std::map<double, hdr_stereo::ExposureInfo> exposure;  // scene time -> exposure
};

double center(const hdr_stereo::ExposureLimits& l) {
  return 0.5 * (l.limit_min + l.limit_max);
}

// Limits (left axis, 0..100), N (right axis) and the effective setting of
// every frame over scene time; the lamp's on interval shaded.
void plot(const Record& r, double end, double lamp_on, double lamp_off, const std::string& path) {
  const int w = 1000, h = 520, left = 70, right = 80, top = 40, bottom = 50;
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto x = [&](double t) { return static_cast<int>(left + t / end * (w - left - right)); };
  auto y = [&](double e) { return static_cast<int>(h - bottom - e / 100.0 * (h - top - bottom)); };
  uint32_t n_max = 1;
  for (const auto& [t, n] : r.n) n_max = std::max(n_max, n);
  auto yn = [&](double n) { return y(100.0 * n / n_max); };
  cv::rectangle(image, {x(lamp_on), top}, {x(lamp_off), h - bottom}, {170, 245, 255}, cv::FILLED);
  cv::rectangle(image, {left, top}, {w - right, h - bottom}, {0, 0, 0});
  for (int e = 0; e <= 100; e += 20) {
    cv::line(image, {left - 5, y(e)}, {left, y(e)}, {0, 0, 0});
    cv::putText(image, std::to_string(e), {left - 40, y(e) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0});
    const std::string n_label = std::to_string(static_cast<int>(n_max * e / 100.0));
    cv::putText(image, n_label, {w - right + 5, y(e) + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 120, 0});
  }
  for (int t = 0; t <= end; t += 5) {
    cv::line(image, {x(t), h - bottom}, {x(t), h - bottom + 5}, {0, 0, 0});
    cv::putText(image, std::to_string(t), {x(t) - 8, h - bottom + 22}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, {0, 0, 0});
  }
  for (const auto& [t, e] : r.exposure) {
    cv::circle(image, {x(t), y(e.effective_setting)}, 1, {190, 190, 190}, cv::FILLED);
  }
  cv::Point previous_n(-1, -1);
  for (const auto& [t, n] : r.n) {
    const cv::Point p(x(t), yn(n));
    if (previous_n.x >= 0) cv::line(image, previous_n, p, {0, 160, 0});
    previous_n = p;
  }
  double t0 = 0.0, lo = 0.0, hi = 100.0;
  auto step = [&](double t1) {
    cv::line(image, {x(t0), y(lo)}, {x(t1), y(lo)}, {200, 0, 0}, 2);
    cv::line(image, {x(t0), y(hi)}, {x(t1), y(hi)}, {0, 0, 200}, 2);
  };
  for (const auto& l : r.limits) {
    step(l.t);
    t0 = l.t;
    lo = l.limits.limit_min;
    hi = l.limits.limit_max;
  }
  step(end);
  cv::putText(image,
              "exposure limits Emin (blue), Emax (red) [setting 0..100]; N valid disparities "
              "(green, right axis); frame settings (grey); lamp on (yellow)",
              {10, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0});
  cv::putText(image, "scene time [s]", {w / 2 - 50, h - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              {0, 0, 0});
  cv::imwrite(path, image);
}

TEST(CameraNodeLamp, LimitsFollowTheLamp) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const double clock_start = pnh.param("clock_start", 1.0);
  const double lamp_on = pnh.param("lamp_on", 10.0);
  const double lamp_off = pnh.param("lamp_off", 20.0);
  const double period = pnh.param("probe_period", 5.0);
  const double end = pnh.param("end", lamp_off + 2 * period + 1.0);
  const double wall_timeout = pnh.param("wall_timeout", 200.0);
  const std::string plot_path = pnh.param<std::string>("plot_path", "/tmp/camera_node_lamp.png");
  const std::string csv_path = pnh.param<std::string>("csv_path", "/tmp/camera_node_lamp.csv");
  const std::string limits_mode = pnh.param<std::string>("limits", "paper");
  const double recovery_bound = pnh.param("recovery_bound", 1.0);  // adaptive [s]

  Record r;
  auto limits_sub = nh.subscribe<hdr_stereo::ExposureLimits>(
      "exposure_limits", 20, [&](const hdr_stereo::ExposureLimitsConstPtr& m) {
        r.limits.push_back({m->header.stamp.toSec() - clock_start, *m});
      });
  auto stats_sub = nh.subscribe<hdr_stereo::DisparityStats>(
      "disparity_stats", 200, [&](const hdr_stereo::DisparityStatsConstPtr& m) {
        r.n[m->header.stamp.toSec() - clock_start] = m->valid_count;
      });
  auto info_sub = nh.subscribe<hdr_stereo::ExposureInfo>(
      "exposure_info", 200, [&](const hdr_stereo::ExposureInfoConstPtr& m) {
        r.exposure[m->header.stamp.toSec() - clock_start] = *m;
      });
  hdr_stereo::test::spinUntil(
      [&] { return !ros::Time::now().isZero() && ros::Time::now().toSec() - clock_start >= end; },
      wall_timeout, 0.01);
  ASSERT_GE(ros::Time::now().toSec() - clock_start, end) << "simulated time did not reach the end";

  plot(r, end, lamp_on, lamp_off, plot_path);
  std::ofstream csv(csv_path);
  csv << "t_s,limit_min,limit_max,updated,full_range,threshold,N at probe settings\n";
  for (const auto& l : r.limits) {
    csv << l.t << "," << l.limits.limit_min << "," << l.limits.limit_max << ","
        << int(l.limits.limits_updated) << "," << int(l.limits.fell_back_to_full_range) << ","
        << l.limits.threshold_count;
    for (auto n : l.limits.valid_counts) csv << "," << n;
    csv << "\n";
    std::printf("limits at %6.2f s: [%6.2f, %6.2f] %s N:", l.t, l.limits.limit_min,
                l.limits.limit_max, l.limits.limits_updated ? "updated" : "kept");
    for (auto n : l.limits.valid_counts) std::printf(" %u", n);
    std::printf("  (%s)\n", l.limits.status.c_str());
  }
  for (const auto& l : r.limits) EXPECT_EQ(l.limits.limits_mode, limits_mode);
  std::printf("plot: %s, table: %s\n", plot_path.c_str(), csv_path.c_str());

  // Every probe got all its N (the camera waits for them on simulated time).
  for (const auto& l : r.limits)
    EXPECT_TRUE(l.limits.limits_updated) << l.t << ": " << l.limits.status;
  auto last_before = [&](double t) -> const LimitsAt* {
    const LimitsAt* found = nullptr;
    for (const auto& l : r.limits) {
      if (l.t <= t) found = &l;
    }
    return found;
  };
  const LimitsAt* off = last_before(lamp_on);
  ASSERT_NE(off, nullptr) << "no probe finished before the lamp went on";
  // Half a probe spacing: a move the probe resolves, not noise.
  const double margin = 0.5 * 100.0 / 7.0;
  if (limits_mode == "adaptive") {
    // The lowest chosen setting follows the lit partition, which needs short exposures.
    const LimitsAt* on = nullptr;
    for (const auto& l : r.limits) {
      if (!on && l.t > lamp_on && l.t <= lamp_on + recovery_bound &&
          l.limits.limit_min < off->limits.limit_min - margin) {
        on = &l;
      }
    }
    ASSERT_NE(on, nullptr) << "adaptive settings did not move to lower settings within "
                           << recovery_bound << " s of the lamp going on (before: ["
                           << off->limits.limit_min << ", " << off->limits.limit_max << "])";
    const auto& counts = on->limits.valid_counts;
    ASSERT_FALSE(counts.empty());
    EXPECT_GT(on->limits.covered_count, *std::max_element(counts.begin(), counts.end()))
        << "with the lamp on, the chosen settings should together see more than any one";
    EXPECT_EQ(on->limits.cycle_settings.size(), 5u);
    std::printf("lamp on at %.1f s: settings moved at %.2f s from [%.2f, %.2f] to [%.2f, %.2f]\n",
                lamp_on, on->t, off->limits.limit_min, off->limits.limit_max, on->limits.limit_min,
                on->limits.limit_max);
    const LimitsAt* back = nullptr;
    for (const auto& l : r.limits) {
      if (!back && l.t > lamp_off && l.t <= lamp_off + recovery_bound &&
          std::abs(l.limits.limit_min - off->limits.limit_min) < margin) {
        back = &l;
      }
    }
    ASSERT_NE(back, nullptr) << "adaptive settings did not return within " << recovery_bound
                             << " s of the lamp going off";
    std::printf("lamp off at %.1f s: settings back at %.2f s to [%.2f, %.2f]\n", lamp_off, back->t,
                back->limits.limit_min, back->limits.limit_max);
    return;
  }
  const LimitsAt* on = nullptr;
  for (const auto& l : r.limits) {
    if (l.t > lamp_on && l.t <= lamp_on + 2 * period && !on &&
        center(l.limits) < center(off->limits) - margin &&
        l.limits.limit_min < off->limits.limit_min) {
      on = &l;
    }
  }
  ASSERT_NE(on, nullptr) << "limits did not move to lower settings within two probe periods of the "
                            "lamp going on (before: ["
                         << off->limits.limit_min << ", " << off->limits.limit_max << "])";
  std::printf("lamp on at %.1f s: limits moved at %.2f s from [%.2f, %.2f] to [%.2f, %.2f]\n",
              lamp_on, on->t, off->limits.limit_min, off->limits.limit_max, on->limits.limit_min,
              on->limits.limit_max);
  const LimitsAt* lit = last_before(lamp_off);
  const LimitsAt* back = nullptr;
  for (const auto& l : r.limits) {
    if (l.t > lamp_off && l.t <= lamp_off + 2 * period && !back &&
        center(l.limits) > center(lit->limits) + margin &&
        std::abs(center(l.limits) - center(off->limits)) < margin) {
      back = &l;
    }
  }
  ASSERT_NE(back, nullptr)
      << "limits did not return within two probe periods of the lamp going off";
  std::printf("lamp off at %.1f s: limits back at %.2f s to [%.2f, %.2f]\n", lamp_off, back->t,
              back->limits.limit_min, back->limits.limit_max);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_camera_node_lamp");
  return RUN_ALL_TESTS();
}
