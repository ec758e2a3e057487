#pragma once

// soak_monitor: measures a running pipeline for scripts/soak (launch/soak.launch),
// as a node (src/nodes/soak_monitor.cpp) or as a nodelet in the pipeline's
// manager (soak_monitor_nodelet.cpp), where a 1280x960 points2 (39 MB) reaches
// it as a pointer instead of being serialised and sent to another process.
// It follows every frame by its stamp, on wall time: when its exposure_info
// arrived (the camera publishes it with the images: the frame's publication),
// its disparity_stats (matched), its points2 and the map_stats of the cloud
// (integrated). Every second it samples each node's CPU time and resident
// memory from /proc. After ~duration s of wall time from the first frame (plus
// ~grace s for the frames still in flight) it writes soak.csv (per second),
// frames.csv (per frame) and summary.json to ~output_dir, prints the summary
// as one JSON line on stdout and shuts ROS down (the launch file marks it
// required, so the run ends with it; in a manager, the manager ends too).
// scripts/soak draws soak.png from the CSVs (tools/plot_figures, matplotlib).
#include <ros/ros.h>

#include <dirent.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sensor_msgs/PointCloud2.h>
#include "hdr_stereo/DisparityStats.h"
#include "hdr_stereo/ExposureInfo.h"
#include "hdr_stereo/MapStats.h"
#include "hdr_stereo/ros/parameters.h"

// A subscription to any message that starts with a std_msgs/Header, reading only
// its stamp: the soak follows points2 (6 MB per frame) without deserialising it.
struct StampOnly {
  ros::Time stamp;
};

namespace ros {
namespace message_traits {
template <>
struct MD5Sum<StampOnly> {
  static const char* value() { return "*"; }
  static const char* value(const StampOnly&) { return "*"; }
};
template <>
struct DataType<StampOnly> {
  static const char* value() { return "*"; }
  static const char* value(const StampOnly&) { return "*"; }
};
template <>
struct Definition<StampOnly> {
  static const char* value() { return ""; }
  static const char* value(const StampOnly&) { return ""; }
};
}  // namespace message_traits
namespace serialization {
template <>
struct Serializer<StampOnly> {
  template <typename Stream>
  inline static void read(Stream& stream, StampOnly& message) {
    uint32_t seq = 0;
    stream.next(seq);
    stream.next(message.stamp);
    // The rest of the message stays unread.
  }
  template <typename Stream>
  inline static void write(Stream&, const StampOnly&) {}
  inline static uint32_t serializedLength(const StampOnly&) { return 0; }
};
}  // namespace serialization
}  // namespace ros

namespace hdr_stereo_ros::soak {

inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * (values.size() - 1);
  const size_t low = static_cast<size_t>(std::floor(rank));
  const size_t high = std::min(values.size() - 1, low + 1);
  return values[low] + (rank - low) * (values[high] - values[low]);
}

// JSON number (null when not finite).
inline std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

// The pid of the process started as ROS node `name` (its __name:= argument), or 0.
inline int findNodePid(const std::string& name) {
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return 0;
  int found = 0;
  while (dirent* entry = readdir(proc)) {
    const int pid = std::atoi(entry->d_name);
    if (pid <= 0) continue;
    std::ifstream cmdline("/proc/" + std::string(entry->d_name) + "/cmdline");
    std::string argument;
    while (std::getline(cmdline, argument, '\0')) {
      if (argument == "__name:=" + name) {
        found = pid;
        break;
      }
    }
    if (found) break;
  }
  closedir(proc);
  return found;
}

// CPU time (user + system, all threads) [s] and resident memory [MB] of a
// process; false when it is gone.
inline bool sampleProcess(int pid, double* cpu_s, double* rss_mb) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  // Fields after the command name (which may hold spaces), from field 3 on.
  std::istringstream fields(line.substr(line.rfind(')') + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  *cpu_s = static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  *rss_mb = 0.0;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) *rss_mb = std::stod(line.substr(6)) / 1024.0;
  }
  return true;
}

struct Frame {
  double published = -1.0;  // wall time since the first frame [s]; -1: not seen
  double matched = -1.0;
  double points = -1.0;
  double mapped = -1.0;
};

struct NodeSamples {
  std::string name;
  int pid = 0;
  double first_cpu_s = -1.0, first_t = 0.0;
  double last_cpu_s = -1.0, last_t = 0.0;
  std::vector<double> t, cpu_fraction, rss_mb;
};

class SoakMonitor {
 public:
  // in_manager: loaded as a nodelet beside the pipeline's, where points2
  // arrives as the stereo nodelet's shared pointer; a node reads only its
  // stamp from the wire.
  SoakMonitor(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, bool in_manager)
      : nh_(nh), pnh_(pnh) {
    duration_s_ = hdr_stereo_ros::boundedParam(pnh_, "duration", 600.0, 5.0, 86400.0, "s wall");
    grace_s_ = hdr_stereo_ros::boundedParam(pnh_, "grace", 3.0, 0.0, 60.0, "s wall");
    warmup_s_ =
        hdr_stereo_ros::boundedParam(pnh_, "warmup", 60.0, 0.0, 3600.0, "s wall (memory baseline)");
    output_dir_ = pnh_.param<std::string>("output_dir", "results/soak");
    std::vector<std::string> nodes;
    pnh_.param("nodes", nodes, std::vector<std::string>{"camera", "stereo", "mapper"});
    for (const auto& name : nodes) {
      nodes_.emplace_back();
      nodes_.back().name = name;
    }

    const auto hints = ros::TransportHints().tcpNoDelay();
    exposure_sub_ = nh_.subscribe("exposure_info", 200, &SoakMonitor::onExposure, this, hints);
    stats_sub_ = nh_.subscribe("disparity_stats", 200, &SoakMonitor::onStats, this, hints);
    points_sub_ = in_manager ? nh_.subscribe("points2", 5, &SoakMonitor::onCloud, this, hints)
                             : nh_.subscribe("points2", 5, &SoakMonitor::onPoints, this, hints);
    map_sub_ = nh_.subscribe("map_stats", 200, &SoakMonitor::onMap, this, hints);
    sample_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &SoakMonitor::sample, this);
    ROS_INFO("soak_monitor: %.0f s from the first frame; results in %s", duration_s_,
             output_dir_.c_str());
  }

 private:
  double now() const { return (ros::WallTime::now() - start_).toSec(); }

  Frame* frame(const ros::Time& stamp) {
    const auto it = frames_.find(stamp);
    return it == frames_.end() ? nullptr : &it->second;
  }

  void onExposure(const hdr_stereo::ExposureInfoConstPtr& info) {
    if (!started_) {
      started_ = true;
      start_ = ros::WallTime::now();
      ROS_INFO("soak_monitor: first frame, soaking for %.0f s", duration_s_);
    }
    if (now() > duration_s_) return;  // frames after the end are not counted
    frames_[info->header.stamp].published = now();
  }
  void onStats(const hdr_stereo::DisparityStatsConstPtr& stats) {
    if (Frame* f = frame(stats->header.stamp)) f->matched = now();
  }
  void onPoints(const boost::shared_ptr<const StampOnly>& cloud) {
    if (Frame* f = frame(cloud->stamp)) f->points = now();
  }
  void onCloud(const sensor_msgs::PointCloud2ConstPtr& cloud) {
    if (Frame* f = frame(cloud->header.stamp)) f->points = now();
  }
  void onMap(const hdr_stereo::MapStatsConstPtr& stats) {
    if (Frame* f = frame(stats->header.stamp)) f->mapped = now();
    last_map_stats_ = *stats;
  }

  void sample(const ros::WallTimerEvent&) {
    if (!started_) return;
    const double t = now();
    for (NodeSamples& node : nodes_) {
      if (node.pid == 0) node.pid = findNodePid(node.name);
      double cpu_s = 0.0, rss_mb = 0.0;
      if (node.pid == 0 || !sampleProcess(node.pid, &cpu_s, &rss_mb)) continue;
      if (node.first_cpu_s < 0.0) {
        node.first_cpu_s = cpu_s;
        node.first_t = t;
      }
      const double fraction =
          node.last_cpu_s >= 0.0 ? (cpu_s - node.last_cpu_s) / (t - node.last_t) : std::nan("");
      node.last_cpu_s = cpu_s;
      node.last_t = t;
      node.t.push_back(t);
      node.cpu_fraction.push_back(fraction);
      node.rss_mb.push_back(rss_mb);
    }
    sample_t_.push_back(t);
    if (t > duration_s_ + grace_s_) finish();
  }

  // Resident memory at the end over that at the end of the warm-up, minus 1.
  double rssGrowth(const NodeSamples& node) const {
    if (node.rss_mb.size() < 2) return std::nan("");
    const double baseline_t = std::min(warmup_s_, duration_s_ / 2.0);
    size_t i = 0;
    while (i + 1 < node.t.size() && node.t[i] < baseline_t) ++i;
    return node.rss_mb.back() / node.rss_mb[i] - 1.0;
  }

  void finish() {
    sample_timer_.stop();
    if (std::system(("mkdir -p '" + output_dir_ + "'").c_str()) != 0) {
      ROS_ERROR("soak_monitor: cannot create %s", output_dir_.c_str());
    }
    long published = 0, matched = 0, points = 0, integrated = 0;
    std::vector<double> latency_points, latency_map;
    std::ofstream frames_csv(output_dir_ + "/frames.csv");
    frames_csv << "stamp_s,published_s,latency_matched_ms,latency_points_ms,latency_map_ms\n";
    auto ms = [](double from, double to) {
      return to >= 0.0 ? 1000.0 * (to - from) : std::nan("");
    };
    for (const auto& [stamp, f] : frames_) {
      if (f.published < 0.0) continue;  // results of a frame before the first one seen
      ++published;
      if (f.matched >= 0.0) ++matched;
      if (f.points >= 0.0) {
        ++points;
        latency_points.push_back(ms(f.published, f.points));
      }
      if (f.mapped >= 0.0) {
        ++integrated;
        latency_map.push_back(ms(f.published, f.mapped));
      }
      frames_csv << std::fixed << std::setprecision(3) << stamp.toSec() << ',' << f.published << ','
                 << ms(f.published, f.matched) << ',' << ms(f.published, f.points) << ','
                 << ms(f.published, f.mapped) << '\n';
    }

    // Per second: CPU and memory of every node.
    std::ofstream soak_csv(output_dir_ + "/soak.csv");
    soak_csv << "t_s";
    for (const auto& node : nodes_)
      soak_csv << ',' << node.name << "_cpu," << node.name << "_rss_mb";
    soak_csv << '\n';
    for (size_t i = 0; i < sample_t_.size(); ++i) {
      soak_csv << std::fixed << std::setprecision(2) << sample_t_[i];
      for (const auto& node : nodes_) {
        const auto it = std::find(node.t.begin(), node.t.end(), sample_t_[i]);
        if (it == node.t.end()) {
          soak_csv << ",,";
        } else {
          const size_t j = it - node.t.begin();
          soak_csv << ',' << std::setprecision(3) << node.cpu_fraction[j] << ','
                   << std::setprecision(1) << node.rss_mb[j];
        }
      }
      soak_csv << '\n';
    }

    double loads[3] = {0, 0, 0};
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
      if (std::fscanf(f, "%lf %lf %lf", &loads[0], &loads[1], &loads[2]) != 3) loads[0] = -1;
      std::fclose(f);
    }
    double worst_growth = std::nan("");
    std::ostringstream growth, cpu, rss;
    for (const auto& node : nodes_) {
      const double g = rssGrowth(node);
      if (std::isfinite(g) && !(g <= worst_growth)) worst_growth = g;
      const double fraction = node.last_t > node.first_t ? (node.last_cpu_s - node.first_cpu_s) /
                                                               (node.last_t - node.first_t)
                                                         : std::nan("");
      const std::string sep = &node == &nodes_.front() ? "" : ", ";
      growth << sep << '"' << node.name << "\": " << number(g);
      cpu << sep << '"' << node.name << "\": " << number(fraction);
      rss << sep << '"' << node.name
          << "\": " << number(node.rss_mb.empty() ? std::nan("") : node.rss_mb.back());
    }
    std::ostringstream json;
    json << "{\"duration_s\": " << number(duration_s_) << ", \"frames_published\": " << published
         << ", \"publish_rate_hz\": " << number(published / duration_s_)
         << ", \"frames_matched\": " << matched << ", \"clouds_received\": " << points
         << ", \"clouds_integrated\": " << integrated << ", \"dropped_fraction\": "
         << number(published > 0 ? 1.0 - static_cast<double>(integrated) / published : std::nan(""))
         << ", \"mapper_clouds_dropped\": " << last_map_stats_.clouds_dropped
         << ", \"latency_points_p50_ms\": " << number(percentile(latency_points, 50))
         << ", \"latency_points_p95_ms\": " << number(percentile(latency_points, 95))
         << ", \"latency_map_p50_ms\": " << number(percentile(latency_map, 50))
         << ", \"latency_map_p95_ms\": " << number(percentile(latency_map, 95))
         << ", \"rss_growth_fraction\": " << number(worst_growth) << ", \"rss_growth_per_node\": {"
         << growth.str() << "}, \"rss_mb\": {" << rss.str() << "}, \"cpu_fraction\": {" << cpu.str()
         << "}, \"load_average\": [" << loads[0] << ", " << loads[1] << ", " << loads[2] << "]}";
    std::ofstream(output_dir_ + "/summary.json") << json.str() << '\n';

    std::cout << json.str() << std::endl;
    ros::shutdown();
  }

  ros::NodeHandle nh_, pnh_;
  double duration_s_ = 600.0, grace_s_ = 3.0, warmup_s_ = 60.0;
  std::string output_dir_;
  std::vector<NodeSamples> nodes_;
  ros::Subscriber exposure_sub_, stats_sub_, points_sub_, map_sub_;
  ros::WallTimer sample_timer_;
  bool started_ = false;
  ros::WallTime start_;
  std::map<ros::Time, Frame> frames_;
  std::vector<double> sample_t_;
  hdr_stereo::MapStats last_map_stats_;
};

}  // namespace hdr_stereo_ros::soak
