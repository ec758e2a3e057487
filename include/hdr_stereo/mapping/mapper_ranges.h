#pragma once

// The allowed range of every number of the mapper's parameters, in one place:
// OccupancyParams / IntegrationParams::validate() check them, mapper_node reads
// its start parameters against them, and cfg/Mapper.cfg declares the same
// ranges (test_parameter_ranges compares them).

#include <vector>

#include "hdr_stereo/common/parameter_range.h"

namespace hdr_stereo::mapping {

// The constant sensor model's range when max_range is 0 (octomap_server's
// users set theirs) [m]. The simulator's ground truth (the surfaces a perfect
// sensor sees), the benchmarks and the tests that compare maps use this one
// number.
inline constexpr double kConstantModelMaxRange = 15.0;

}  // namespace hdr_stereo::mapping

namespace hdr_stereo::mapping::ranges {

using common::ParameterRange;

// Voxel edge [m]: the node's ~resolution; a map it loads is held to it too.
inline constexpr ParameterRange kResolution{"resolution", 0.01, 10.0};
// What a map may have at all (OccupancyParams, a map file) [m]: wider than
// the node's, so that a file is refused by the node's rule, naming it.
inline constexpr ParameterRange kMapResolution{"resolution", 0.001, 100.0};
inline constexpr ParameterRange kMinRange{"min_range", 0.0, 100.0};  // [m]
// 0: the sensor model's own range [m].
inline constexpr ParameterRange kMaxRange{"max_range", 0.0, 1000.0};
inline constexpr ParameterRange kHitThreshold{"hit_threshold", 1, 1000};  // [points]
// The node's only (how often it publishes markers and clouds) [Hz].
inline constexpr ParameterRange kPublishRate{"publish_rate", 0.01, 50.0};
inline constexpr ParameterRange kThreads{"threads", 1, 64};

// The ranges cfg/Mapper.cfg declares too.
inline std::vector<ParameterRange> mapperConfigRanges() {
  return {kMinRange, kMaxRange, kHitThreshold, kPublishRate};
}

}  // namespace hdr_stereo::mapping::ranges
