#include "hdr_stereo/camera/capture_recovery.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace hdr_stereo::camera {

CaptureRecovery::CaptureRecovery(int max_consecutive_failures, double retry_period_s, Clock clock,
                                 Sleep sleep)
    : max_consecutive_failures_(max_consecutive_failures),
      retry_period_s_(retry_period_s),
      clock_(std::move(clock)),
      sleep_(std::move(sleep)) {
  if (max_consecutive_failures < 1 || !(retry_period_s > 0.0) || !clock_ || !sleep_) {
    throw std::invalid_argument(
        "capture recovery: needs max_consecutive_failures >= 1, retry_period > 0 s, a clock "
        "and a sleep function");
  }
}

std::string CaptureRecovery::retrying() const {
  char text[48];
  std::snprintf(text, sizeof(text), "; retrying every %g s", retry_period_s_);
  return text;
}

bool CaptureRecovery::openDue(double max_wait_s, std::string* error) {
  const double now = clock_();
  if (attempted_open_ && now - last_open_attempt_s_ < retry_period_s_) {
    // Not due yet: wait as a camera without a frame would, at most max_wait_s.
    sleep_(std::min(retry_period_s_ - (now - last_open_attempt_s_), max_wait_s));
    *error = open_error_ + retrying();
    return false;
  }
  attempted_open_ = true;
  last_open_attempt_s_ = now;
  return true;
}

bool CaptureRecovery::opened(bool ok, const std::string& failure, std::string* error) {
  if (!ok) {
    open_error_ = failure;
    reopening_ = true;
    *error = open_error_ + retrying();
    return false;
  }
  consecutive_failures_ = 0;
  reopening_ = false;
  return true;
}

bool CaptureRecovery::captureFailed(const std::string& what, std::string* error) {
  ++consecutive_failures_;
  *error = what + " (" + std::to_string(consecutive_failures_) + " of " +
           std::to_string(max_consecutive_failures_) + " consecutive failures)";
  if (consecutive_failures_ < max_consecutive_failures_) return false;
  open_error_ = what;
  ++reopens_;
  last_reopen_cause_ = what;
  reopening_ = true;
  attempted_open_ = false;  // reopen at the next grab, then at the retry rate
  *error += "; closing the camera to reopen it";
  return true;
}

}  // namespace hdr_stereo::camera
