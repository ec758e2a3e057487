#pragma once

// camera_node's diagnostics, apart from the grab loop: the camera's faults as
// the loop sees them (a run of failed grabs, gaps in the frame numbers,
// frames not at their commanded exposure, probes that kept their limits),
// counted and logged, and the "frame rate", "camera" and "exposure" statuses
// (one wording for every backend's faults, capture_recovery.h).

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "backend.h"
#include "hdr_stereo/exposure/exposure_scheduler.h"
#include "sim_clock.h"

namespace hdr_stereo_ros {

class CameraDiagnostics {
 public:
  // Statuses named by the private namespace, not the process: as a nodelet the
  // process is the manager, shared with the other nodelets. The backend, the
  // scheduler and the clock are the driver's and outlive this.
  CameraDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                    const std::string& backend_name, const Backend& backend,
                    const hdr_stereo::exposure::ExposureScheduler& scheduler, const SimClock& clock,
                    double expected_rate_hz);

  // A grab failed with `error` (a stall or a lost camera begins, or goes on).
  void onGrabFailed(const std::string& error);
  // A frame came: gaps in its numbers are frames missing; an outage ends.
  void onGrabbed(const hdr_stereo::camera::StereoFrame& frame);
  // A frame was not at its commanded exposure (relabelled).
  void onExposureNotTaken() { ++frames_not_at_command_; }
  // A frame was taken mid-transition (exposure_transition.h), by reason.
  // `by_levels`: told from the eyes' levels, not from read-back.
  void onTransition(const std::string& reason, bool by_levels = false) {
    ++transitions_[reason];
    if (by_levels) ++transitions_by_levels_;
  }
  // A frame whose eyes were compared by their levels (an eye's exposure not reported).
  void onEyesComparedByLevels() { ++compared_by_levels_; }
  // A probe ended; `stereo_connected`: a stereo node publishes disparity_stats.
  void onProbeResult(const hdr_stereo::exposure::ProbeResult& result, bool stereo_connected);

  // What the exposure status shows of the driver's state.
  void setResponseDelaySource(uint8_t source) { response_delay_source_ = source; }
  void setCameraAuto(bool camera_auto) { camera_auto_ = camera_auto; }
  // The camera's rate (hardware: the rate read back).
  void setExpectedRate(double hz) { expected_rate_hz_ = hz; }

  void tick() { frame_rate_->tick(); }
  void update() { updater_.update(); }

 private:
  bool responseDelayKnown() const;
  void diagnoseCamera(diagnostic_updater::DiagnosticStatusWrapper& status);
  void diagnoseExposure(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::map<std::string, uint64_t> transitions_;  // frames mid-transition, by reason
  uint64_t compared_by_levels_ = 0;
  uint64_t transitions_by_levels_ = 0;
  std::string backend_name_;
  const Backend& backend_;
  const hdr_stereo::exposure::ExposureScheduler& scheduler_;
  const SimClock& clock_;
  diagnostic_updater::Updater updater_;
  double expected_rate_hz_;
  std::unique_ptr<diagnostic_updater::FrequencyStatus> frame_rate_;

  uint8_t response_delay_source_ = 0;  // ExposureInfo DELAY_*
  bool camera_auto_ = false;
  std::string last_error_;
  uint64_t frames_ = 0;
  uint64_t grab_failures_ = 0;
  uint64_t probes_updated_ = 0;
  uint64_t probes_kept_ = 0;
  uint64_t probes_full_range_ = 0;
  std::string last_probe_status_;
  bool outage_ = false;  // grabs failing since outage_start_
  ros::WallTime outage_start_;
  uint64_t outage_failures_ = 0;
  bool was_reopening_ = false;  // the recovery had closed the camera at the last failure
  uint64_t outages_ = 0;
  std::optional<uint64_t> last_sequence_;
  uint64_t frames_missing_ = 0;
  uint64_t frames_missing_reported_ = 0;  // at the last diagnostics report
  uint64_t not_taken_reported_ = 0;
  uint64_t frames_not_at_command_ = 0;
};

}  // namespace hdr_stereo_ros
