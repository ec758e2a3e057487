#pragma once

// How a camera that stops delivering frames is brought back, one policy for
// every backend (the dc1394 cameras and the simulator's injected faults): a
// failed capture counts; after max_consecutive_failures in a row the camera
// is closed and reopened at the next grab; an open that fails is retried at
// most once per retry period, waiting meanwhile as a camera without a frame
// would (at most a frame period per grab), so the caller's loop never spins
// and never hangs. The texts say what failed, how often in a row, and that
// the camera is being reopened.
//
// Time comes from the backend's clock (wall time on hardware, scene time on
// the simulator); not thread-safe, like the cameras that use it.

#include <functional>
#include <string>

namespace hdr_stereo::camera {

class CaptureRecovery {
 public:
  using Clock = std::function<double()>;      // the backend's time [s]
  using Sleep = std::function<void(double)>;  // waits this long [s]

  // max_consecutive_failures >= 1, retry_period_s > 0 (the backends' options
  // check their ranges; std::invalid_argument here otherwise).
  CaptureRecovery(int max_consecutive_failures, double retry_period_s, Clock clock, Sleep sleep);

  // The camera is closed: true when an open attempt is due now (the first at
  // once). Otherwise waits min(the rest of the retry period, max_wait_s) and
  // sets `error` to the last open failure and the retry note.
  bool openDue(double max_wait_s, std::string* error);
  // The outcome of that attempt (`failure`: why it failed). False sets
  // `error` to the failure and the retry note.
  bool opened(bool ok, const std::string& failure, std::string* error);

  // A failed capture of an open camera: `error` is `what` with the count of
  // failures in a row. True when the camera must be closed now (the count
  // reached the limit); then the error says so, and the next grab reopens.
  bool captureFailed(const std::string& what, std::string* error);
  void captureSucceeded() { consecutive_failures_ = 0; }

  int maxConsecutiveFailures() const { return max_consecutive_failures_; }
  double retryPeriod() const { return retry_period_s_; }
  int consecutiveFailures() const { return consecutive_failures_; }
  // Closed after failures (or never opened yet) and not open again.
  bool reopening() const { return reopening_; }
  // Times the camera was closed to be reopened, and the failure that closed it last.
  int reopens() const { return reopens_; }
  const std::string& lastReopenCause() const { return last_reopen_cause_; }

 private:
  std::string retrying() const;

  int max_consecutive_failures_;
  double retry_period_s_;
  Clock clock_;
  Sleep sleep_;
  bool attempted_open_ = false;
  double last_open_attempt_s_ = 0.0;
  std::string open_error_;
  int consecutive_failures_ = 0;
  bool reopening_ = false;
  int reopens_ = 0;
  std::string last_reopen_cause_;
};

}  // namespace hdr_stereo::camera
