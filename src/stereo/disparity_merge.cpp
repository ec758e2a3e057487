#include "hdr_stereo/stereo/disparity_merge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hdr_stereo::stereo {

void DisparityMerger::reset() {
  merged_ = DisparityImage();
  best_valid_confidence_.release();
  sources_ = 0;
}

void DisparityMerger::add(const DisparityImage& source) {
  if (source.disparity.type() != CV_32FC1 || source.confidence.type() != CV_32FC1 ||
      source.disparity.size() != source.confidence.size()) {
    throw std::invalid_argument(
        "disparity merge: a source needs CV_32FC1 disparity and confidence of one size");
  }
  if (sources_ == 0) {
    merged_.disparity = source.disparity.clone();
    merged_.confidence = source.confidence.clone();
    best_valid_confidence_.create(source.disparity.size(), CV_32FC1);
    for (int y = 0; y < source.disparity.rows; ++y) {
      const float* d = source.disparity.ptr<float>(y);
      const float* c = source.confidence.ptr<float>(y);
      float* best = best_valid_confidence_.ptr<float>(y);
      for (int x = 0; x < source.disparity.cols; ++x) best[x] = std::isnan(d[x]) ? -1.0f : c[x];
    }
    sources_ = 1;
    return;
  }
  if (source.disparity.size() != merged_.disparity.size()) {
    throw std::invalid_argument("disparity merge: sources differ in size");
  }
  for (int y = 0; y < source.disparity.rows; ++y) {
    const float* d = source.disparity.ptr<float>(y);
    const float* c = source.confidence.ptr<float>(y);
    float* md = merged_.disparity.ptr<float>(y);
    float* mc = merged_.confidence.ptr<float>(y);
    float* best = best_valid_confidence_.ptr<float>(y);
    for (int x = 0; x < source.disparity.cols; ++x) {
      if (!std::isnan(d[x]) && c[x] > best[x]) {
        best[x] = c[x];
        md[x] = d[x];
        mc[x] = c[x];
      } else if (best[x] < 0.0f && c[x] > mc[x]) {
        mc[x] = c[x];  // still unmatched: keep the highest texture seen
      }
    }
  }
  ++sources_;
}

CycleMerger::CycleMerger(int frames_per_merge) : frames_per_merge_(std::max(1, frames_per_merge)) {}

void CycleMerger::place(bool tagged, uint64_t bit, bool size_changed) {
  if (tagged != set_tagged_ || (indices_seen_ & bit) || size_changed) {
    current_.reset();
    indices_seen_ = 0;
    lost_ = 0;
  }
  set_tagged_ = tagged;
  indices_seen_ |= bit;
}

bool CycleMerger::setDone(bool tagged, int n_exposures) const {
  return tagged ? indices_seen_ ==
                      (n_exposures == 64 ? ~uint64_t{0} : (uint64_t{1} << n_exposures) - 1)
                : current_.sourceCount() >= frames_per_merge_;
}

bool CycleMerger::add(const DisparityImage& frame, int cycle_index, int n_exposures) {
  const bool tagged =
      n_exposures > 0 && n_exposures <= 64 && cycle_index >= 0 && cycle_index < n_exposures;
  const uint64_t bit = tagged ? uint64_t{1} << cycle_index : 0;
  const bool size_changed =
      current_.sourceCount() > 0 && current_.merged().disparity.size() != frame.disparity.size();
  place(tagged, bit, size_changed);
  current_.add(frame);
  const bool done = setDone(tagged, n_exposures);
  if (done) complete();
  return done;
}

bool CycleMerger::lose(const MergeTag& tag) {
  if (tag.size < 1 || tag.size > 64 || tag.index < 0 || tag.index >= tag.size) {
    throw std::invalid_argument("cycle merge: lost set index " + std::to_string(tag.index) +
                                " of size " + std::to_string(tag.size) +
                                " is outside [0, size) with size in [1, 64]");
  }
  place(true, uint64_t{1} << tag.index, false);
  ++lost_;
  if (!setDone(true, tag.size)) return false;
  if (current_.sourceCount() == 0) {  // every place lost: nothing to merge
    indices_seen_ = 0;
    lost_ = 0;
    return false;
  }
  complete();
  return true;
}

bool CycleMerger::add(const DisparityImage& frame, const MergeTag& tag) {
  switch (tag.kind) {
    case MergeTag::Kind::kSet:
      // A set tag out of range would be merged as a group: refuse it instead.
      if (tag.size < 1 || tag.size > 64 || tag.index < 0 || tag.index >= tag.size) {
        throw std::invalid_argument("cycle merge: set index " + std::to_string(tag.index) +
                                    " of size " + std::to_string(tag.size) +
                                    " is outside [0, size) with size in [1, 64]");
      }
      return add(frame, tag.index, tag.size);
    case MergeTag::Kind::kGroup:
      return add(frame, 0, 0);
    case MergeTag::Kind::kLost:
      return lose(tag);
    case MergeTag::Kind::kNone:
      return false;
  }
  return false;
}

void CycleMerger::complete() {
  merged_.disparity = current_.merged().disparity.clone();
  merged_.confidence = current_.merged().confidence.clone();
  merged_frames_ = current_.sourceCount() + lost_;
  current_.reset();
  indices_seen_ = 0;
  lost_ = 0;
}

DisparityImage mergeByConfidence(const std::vector<DisparityImage>& sources) {
  if (sources.empty()) throw std::invalid_argument("disparity merge: no sources");
  DisparityMerger merger;
  for (const auto& source : sources) merger.add(source);
  return merger.merged();
}

}  // namespace hdr_stereo::stereo
