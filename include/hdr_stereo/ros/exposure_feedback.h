#pragma once

// The exposure loop's messages <-> core types, both directions in one place:
// ExposureInfo -> the merge tag stereo_node merges a frame by, and the valid
// mask stereo_node sends back with DisparityStats for the camera's coverage
// choice.

#include <hdr_stereo/DisparityStats.h>
#include <hdr_stereo/ExposureInfo.h>

#include <optional>
#include <string>

#include "hdr_stereo/stereo/disparity_merge.h"
#include "hdr_stereo/stereo/valid_mask.h"

namespace hdr_stereo_ros {

// nullptr (no ExposureInfo for the frame): grouped. MERGE_BY_MODE (publishers
// before the merge fields): bracket frames are set members at cycle_index of
// n_exposures, probe frames not merged, others grouped. A set tag out of range
// is refused with std::invalid_argument naming the fields.
hdr_stereo::stereo::MergeTag mergeTagOf(const hdr_stereo::ExposureInfo* info);

// Empty when every number of `info` is usable; else the first field that is
// not finite, or a setting outside [0, 100], with its value. stereo_node
// refuses such an ExposureInfo (it would be copied into disparity_stats).
std::string exposureInfoError(const hdr_stereo::ExposureInfo& info);

void attachValidMask(const hdr_stereo::stereo::ValidMask& mask, hdr_stereo::DisparityStats* stats);
// Empty when the message has no mask; `error` says what is wrong when its
// size and byte count disagree (the mask is then not used).
std::optional<hdr_stereo::stereo::ValidMask> validMaskOf(const hdr_stereo::DisparityStats& stats,
                                                         std::string* error);

}  // namespace hdr_stereo_ros
