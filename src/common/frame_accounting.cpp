#include "hdr_stereo/common/frame_accounting.h"

namespace hdr_stereo {

namespace {
uint64_t countUpTo(const std::set<double>& stamps, double end_s) {
  uint64_t n = 0;
  for (auto it = stamps.begin(); it != stamps.end() && *it <= end_s; ++it) ++n;
  return n;
}
}  // namespace

void FrameAccounting::onMatched(double stamp_s) {
  published_.insert(stamp_s);
  matched_.insert(stamp_s);
}

void FrameAccounting::onIntegrated(double stamp_s) {
  published_.insert(stamp_s);
  matched_.insert(stamp_s);
  integrated_.insert(stamp_s);
}

FrameCounts FrameAccounting::countsUpTo(double end_s) const {
  FrameCounts counts;
  counts.published = countUpTo(published_, end_s);
  counts.matched = countUpTo(matched_, end_s);
  counts.integrated = countUpTo(integrated_, end_s);
  return counts;
}

bool FrameAccounting::drainedPast(double end_s) const {
  auto past = [end_s](const std::set<double>& stamps) {
    return !stamps.empty() && *stamps.rbegin() > end_s;
  };
  return past(matched_) && past(integrated_);
}

}  // namespace hdr_stereo
