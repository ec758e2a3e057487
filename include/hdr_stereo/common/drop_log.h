#pragma once

// Inputs a node drops (a malformed image, a cloud without a pose), counted per
// reason, and when to say so in the log: the first drop of each reason at
// once, then at most one line per reason and period, carrying the count. One
// throttle per reason, so a second kind of fault is never hidden behind a
// first that keeps recurring.

#include <cstdint>
#include <map>
#include <string>

namespace hdr_stereo {

class DropLog {
 public:
  explicit DropLog(double period_s = 5.0) : period_s_(period_s) {}

  // Counts one drop for `reason` (a short fixed name such as "image", not the
  // message text, which carries sizes) at time `now_s`; true when this drop
  // should be logged now.
  bool count(const std::string& reason, double now_s);
  // Counts one drop for `reason` that is not to be logged on its own (an
  // expected one); the next logged line's count includes it.
  void countQuietly(const std::string& reason);

  // Drops of `reason` since start or reset (0 for a reason never seen).
  std::uint64_t count(const std::string& reason) const;
  // Drops of `reason` not logged since its last logged one.
  std::uint64_t unlogged(const std::string& reason) const;
  std::uint64_t total() const { return total_; }
  // Every reason seen and its count, in name order.
  std::map<std::string, std::uint64_t> counts() const;
  void reset();

 private:
  struct Reason {
    std::uint64_t count = 0;
    std::uint64_t unlogged = 0;
    double last_logged_s = 0.0;
    bool logged = false;  // a reason's first counted drop is logged at once
  };
  double period_s_;
  std::map<std::string, Reason> reasons_;
  std::uint64_t total_ = 0;
};

}  // namespace hdr_stereo
