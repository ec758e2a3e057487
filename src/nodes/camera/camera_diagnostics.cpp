#include "camera_diagnostics.h"

#include <hdr_stereo/ExposureInfo.h>

namespace hdr_stereo_ros {

CameraDiagnostics::CameraDiagnostics(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                     const std::string& backend_name, const Backend& backend,
                                     const hdr_stereo::exposure::ExposureScheduler& scheduler,
                                     const SimClock& clock, double expected_rate_hz)
    : backend_name_(backend_name),
      backend_(backend),
      scheduler_(scheduler),
      clock_(clock),
      updater_(nh, pnh, pnh.getNamespace()),
      expected_rate_hz_(expected_rate_hz) {
  updater_.setHardwareID(backend_.hardware_id);
  frame_rate_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&expected_rate_hz_, &expected_rate_hz_, 0.1, 10),
      "frame rate");
  updater_.add(*frame_rate_);
  updater_.add("camera", this, &CameraDiagnostics::diagnoseCamera);
  updater_.add("exposure", this, &CameraDiagnostics::diagnoseExposure);
}

void CameraDiagnostics::onGrabFailed(const std::string& error) {
  ++grab_failures_;
  last_error_ = error;
  if (!outage_) {
    // A stall or a lost camera begins: said at once, not at the next period.
    outage_ = true;
    ++outages_;
    outage_start_ = ros::WallTime::now();
    outage_failures_ = 0;
    updater_.force_update();
  }
  ++outage_failures_;
  // The camera closed to be reopened: said at once too.
  const auto* recovery = backend_.camera->recovery();
  const bool reopening = recovery && recovery->reopening();
  if (reopening && !was_reopening_) updater_.force_update();
  was_reopening_ = reopening;
}

void CameraDiagnostics::onGrabbed(const hdr_stereo::camera::StereoFrame& frame) {
  last_error_.clear();
  ++frames_;
  // Frames that never came (dropped, lost in a stall) show as a gap in the
  // backend's frame numbers.
  if (last_sequence_ && frame.sequence > *last_sequence_ + 1) {
    frames_missing_ += frame.sequence - *last_sequence_ - 1;
  }
  last_sequence_ = frame.sequence;
  was_reopening_ = false;
  if (!outage_) return;
  outage_ = false;
  const auto* recovery = backend_.camera->recovery();
  const std::string reopened =
      recovery && recovery->reopens() > 0
          ? "; reopened " + std::to_string(recovery->reopens()) + " time(s) so far"
          : "";
  ROS_WARN("camera_node (%s): frames again after %llu failed grab(s) over %.2f s (wall)%s",
           backend_name_.c_str(), static_cast<unsigned long long>(outage_failures_),
           (ros::WallTime::now() - outage_start_).toSec(), reopened.c_str());
  updater_.force_update();
}

void CameraDiagnostics::onProbeResult(const hdr_stereo::exposure::ProbeResult& result,
                                      bool stereo_connected) {
  if (!result.limits_updated) {
    ++probes_kept_;
    // Without a stereo node nothing can be measured: a camera run alone (for
    // calibration, or recording) keeps its settings, as it should.
    if (stereo_connected) {
      ROS_WARN("camera_node: limit probe: %s", result.status.c_str());
    } else {
      ROS_INFO_ONCE("camera_node: limit probe: no disparity_stats publisher (no stereo node): %s",
                    result.status.c_str());
    }
  } else {
    result.fell_back_to_full_range ? ++probes_full_range_ : ++probes_updated_;
    ROS_DEBUG("camera_node: limit probe: %s", result.status.c_str());
  }
  last_probe_status_ = result.status;
}

bool CameraDiagnostics::responseDelayKnown() const {
  return response_delay_source_ != hdr_stereo::ExposureInfo::DELAY_ASSUMED;
}

void CameraDiagnostics::diagnoseCamera(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // One wording for every backend's faults (capture_recovery.h): what failed,
  // that the camera is being reopened, and after recovery how often it was.
  const auto* recovery = backend_.camera->recovery();
  const int reopens = recovery ? recovery->reopens() : 0;
  const uint64_t not_taken = static_cast<uint64_t>(scheduler_.commandsNotTaken());
  if (!last_error_.empty()) {
    const bool reopening = recovery && recovery->reopening();
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   (reopening ? "camera lost, reconnecting: " : "no frame: ") + last_error_);
  } else if (frames_missing_ > frames_missing_reported_ || not_taken > not_taken_reported_) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "capturing; since the last report %llu frame(s) missing, %llu exposure "
                    "command(s) not taken (sent again)",
                    static_cast<unsigned long long>(frames_missing_ - frames_missing_reported_),
                    static_cast<unsigned long long>(not_taken - not_taken_reported_));
  } else {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   reopens == 0 ? std::string("capturing")
                                : "capturing; recovered after " + std::to_string(reopens) +
                                      " reopen(s), last because: " + recovery->lastReopenCause());
  }
  frames_missing_reported_ = frames_missing_;
  not_taken_reported_ = not_taken;
  status.add("backend", backend_name_);
  status.add("frames", frames_);
  status.add("failed grabs", grab_failures_);
  status.add("frames missing (gaps in the frame numbers)", frames_missing_);
  status.add("stalls (runs of failed grabs)", outages_);
  status.add("exposure commands not taken (sent again)", not_taken);
  status.add("frames not at their commanded exposure (relabelled)", frames_not_at_command_);
  for (const char* reason : {"eyes_apart", "shutter_gain_apart", "not_as_labelled"}) {
    const auto it = transitions_.find(reason);
    status.add(std::string("frames mid-transition: ") + reason,
               it == transitions_.end() ? 0 : it->second);
  }
  status.add("frames whose eyes were compared by their levels (exposure not reported)",
             compared_by_levels_);
  status.add("frames mid-transition told by levels", transitions_by_levels_);
  if (recovery) {
    status.add("reopens", reopens);
    status.add("last reopen cause", recovery->lastReopenCause());
    status.add("max consecutive failures", recovery->maxConsecutiveFailures());
    status.add("retry period [s]", recovery->retryPeriod());
  }
  if (backend_.sim_faults) {
    const auto& injected = backend_.sim_faults->injected();
    status.add("injected: dropped frames", injected.dropped_frames);
    status.add("injected: stalled grabs", injected.stalled_grabs);
    status.add("injected: disconnected grabs", injected.disconnected_grabs);
    status.add("injected: failed exposure commands", injected.failed_exposure_commands);
    status.add("capture timeout [s]", backend_.sim_faults->captureTimeout());
  }
  if (backend_.dc1394) {
    const auto& dc1394 = backend_.dc1394->status();
    status.add("frames dropped to keep the eyes in step", dc1394.frames_dropped);
    status.add("frame rate read back [Hz]", dc1394.frame_rate_hz);
    if (!dc1394.frame_rate_note.empty()) status.add("frame rate", dc1394.frame_rate_note);
    status.add("frame period measured [s]", dc1394.measured_period_s);
    if (!dc1394.format7_packets.empty()) status.add("format7 packets", dc1394.format7_packets);
    status.add("eye offset, right - left [ms]", dc1394.eye_offset_s * 1e3);
    status.add("frames behind (already in the ring)", dc1394.frames_behind);
    status.add("corrupt frames (embedded counter)", dc1394.corrupt_frames);
    status.add("last corrupt frame", dc1394.last_corrupt_frame);
    status.add("shutter delay [frames]", dc1394.shutter_delay_frames);
    status.add("gain delay [frames]", dc1394.gain_delay_frames);
    status.add("delay measurement", dc1394.delay_measurement);
    status.add("exposure writes not taken", dc1394.exposure_mismatches);
    status.add("last exposure write not taken", dc1394.last_exposure_mismatch);
    status.add("camera auto exposure refused", dc1394.auto_exposure_error);
    status.add("exposure embedded in frames", dc1394.embedded_exposure);
    status.add("little-endian pixels", dc1394.little_endian);
    status.add("bayer", dc1394.bayer.empty() ? "none" : dc1394.bayer);
    status.add("capture timeout [s]", backend_.dc1394->captureTimeout());
  }
}

void CameraDiagnostics::diagnoseExposure(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const auto& limits = scheduler_.limits();
  const auto level = probes_kept_ > 0 || clock_.statsWaitsTimedOut() > 0
                         ? diagnostic_msgs::DiagnosticStatus::WARN
                         : diagnostic_msgs::DiagnosticStatus::OK;
  status.summary(level, last_probe_status_.empty() ? "no probe finished yet" : last_probe_status_);
  status.add("mode", hdr_stereo::exposure::exposureModeName(scheduler_.config().mode));
  status.add("limits", hdr_stereo::exposure::limitsModeName(scheduler_.config().limits));
  status.add("response delay [s]", scheduler_.config().response_delay_s);
  status.add("response delay", response_delay_source_ == hdr_stereo::ExposureInfo::DELAY_MEASURED
                                   ? "measured"
                               : responseDelayKnown() ? "known"
                                                      : "assumed (settle time)");
  status.add("probes on a drop of N", scheduler_.reprobesOnDrop());
  status.add("probes restarted (frames missing)", scheduler_.probeRestarts());
  status.add("limit min", limits.min);
  status.add("limit max", limits.max);
  status.add("probes updated", probes_updated_);
  status.add("probes kept (N missing)", probes_kept_);
  status.add("probes fell back to full range", probes_full_range_);
  status.add("probe N waits timed out", clock_.statsWaitsTimedOut());
  status.add("camera auto exposure", camera_auto_);
}

}  // namespace hdr_stereo_ros
