#include "hdr_stereo/mapping/mapper_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hdr_stereo/mapping/mapper_ranges.h"

namespace hdr_stereo::mapping {

namespace {

// "" when min <= value <= max (NaN fails), else the field and its range.
std::string checkRange(const char* name, double value, double min, double max) {
  return common::outsideRange(name, value, min, max);
}

std::string checkRange(const common::ParameterRange& range, double value) {
  return common::outsideRange(range, value);
}

}  // namespace

std::string OccupancyParams::validate() const {
  for (const std::string& error :
       {checkRange(ranges::kMapResolution, resolution), checkRange("prob_hit", prob_hit, 0.5, 1.0),
        checkRange("prob_miss", prob_miss, 0.0, 0.5), checkRange("clamp_min", clamp_min, 0.0, 0.5),
        checkRange("clamp_max", clamp_max, 0.5, 1.0)}) {
    if (!error.empty()) return error;
  }
  // Probabilities of exactly 0 or 1 are infinite log-odds.
  if (prob_hit >= 1.0 || prob_miss <= 0.0 || clamp_min <= 0.0 || clamp_max >= 1.0) {
    return "prob_hit, clamp_max must be < 1 and prob_miss, clamp_min > 0 (finite log-odds)";
  }
  return "";
}

std::unique_ptr<octomap::OcTree> makeOcTree(const OccupancyParams& params) {
  auto tree = std::make_unique<octomap::OcTree>(params.resolution);
  tree->setProbHit(params.prob_hit);
  tree->setProbMiss(params.prob_miss);
  tree->setClampingThresMin(params.clamp_min);
  tree->setClampingThresMax(params.clamp_max);
  return tree;
}

const char* sensorModelName(SensorModel model) {
  return common::enumName(kSensorModelNames, model);
}

SensorModel parseSensorModel(const std::string& name) {
  return common::parseEnum(kSensorModelNames, "sensor_model", name);
}

std::string IntegrationParams::validate() const {
  for (const std::string& error :
       {checkRange(ranges::kMinRange, min_range), checkRange(ranges::kMaxRange, max_range),
        checkRange(ranges::kHitThreshold, hit_threshold), checkRange(ranges::kThreads, threads)}) {
    if (!error.empty()) return error;
  }
  if (!(constantModelMaxRange() > min_range)) {
    return "max_range must be greater than min_range (0: the sensor model's own range)";
  }
  return "";
}

}  // namespace hdr_stereo::mapping
