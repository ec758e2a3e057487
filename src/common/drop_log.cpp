#include "hdr_stereo/common/drop_log.h"

namespace hdr_stereo {

bool DropLog::count(const std::string& reason, double now_s) {
  ++total_;
  Reason& r = reasons_[reason];
  ++r.count;
  if (!r.logged || now_s - r.last_logged_s >= period_s_ || now_s < r.last_logged_s) {
    r.logged = true;
    r.last_logged_s = now_s;
    r.unlogged = 0;
    return true;
  }
  ++r.unlogged;
  return false;
}

void DropLog::countQuietly(const std::string& reason) {
  ++total_;
  Reason& r = reasons_[reason];
  ++r.count;
  ++r.unlogged;
}

std::uint64_t DropLog::count(const std::string& reason) const {
  const auto it = reasons_.find(reason);
  return it == reasons_.end() ? 0 : it->second.count;
}

std::uint64_t DropLog::unlogged(const std::string& reason) const {
  const auto it = reasons_.find(reason);
  return it == reasons_.end() ? 0 : it->second.unlogged;
}

std::map<std::string, std::uint64_t> DropLog::counts() const {
  std::map<std::string, std::uint64_t> counts;
  for (const auto& [name, reason] : reasons_) counts[name] = reason.count;
  return counts;
}

void DropLog::reset() {
  reasons_.clear();
  total_ = 0;
}

}  // namespace hdr_stereo
