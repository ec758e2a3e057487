#pragma once

// Which setting a frame was exposed at, when the camera does not say: the
// latest command issued at least the camera's response delay before the frame.

#include <deque>
#include <optional>

namespace hdr_stereo {
namespace exposure {

class CommandHistory {
 public:
  explicit CommandHistory(double response_delay_s) : response_delay_s_(response_delay_s) {}

  // `setting` commanded at `time_s` (non-decreasing times).
  void record(double time_s, double setting);
  // The setting in force for a frame captured at `stamp_s`; empty before any
  // command is old enough.
  std::optional<double> effectiveAt(double stamp_s) const;

 private:
  struct Command {
    double time_s;
    double setting;
  };
  double response_delay_s_;
  std::deque<Command> commands_;
};

}  // namespace exposure
}  // namespace hdr_stereo
