#include "hdr_stereo/exposure/command_history.h"

namespace hdr_stereo {
namespace exposure {
namespace {
constexpr double kStampTolerance = 1e-6;  // [s]
constexpr size_t kMaxCommands = 256;      // ~10 s at 25 Hz, far beyond any response delay
}  // namespace

void CommandHistory::record(double time_s, double setting) {
  commands_.push_back({time_s, setting});
  if (commands_.size() > kMaxCommands) commands_.pop_front();
}

std::optional<double> CommandHistory::effectiveAt(double stamp_s) const {
  for (auto it = commands_.rbegin(); it != commands_.rend(); ++it) {
    if (it->time_s + response_delay_s_ <= stamp_s + kStampTolerance) return it->setting;
  }
  return std::nullopt;
}

}  // namespace exposure
}  // namespace hdr_stereo
