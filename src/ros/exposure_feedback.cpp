#include "hdr_stereo/ros/exposure_feedback.h"

#include <cmath>
#include <sstream>
#include <utility>

#include <stdexcept>

namespace hdr_stereo_ros {

using hdr_stereo::ExposureInfo;
using hdr_stereo::stereo::MergeTag;

MergeTag mergeTagOf(const ExposureInfo* info) {
  if (!info) return MergeTag::group();
  auto set = [](uint32_t index, uint32_t size, const char* fields) {
    if (size < 1 || size > 64 || index >= size) {
      throw std::invalid_argument(std::string("ExposureInfo ") + fields + " = " +
                                  std::to_string(index) + " of " + std::to_string(size) +
                                  " is no place in a set of 1 .. 64");
    }
    return MergeTag::set(static_cast<int>(index), static_cast<int>(size));
  };
  switch (info->merge) {
    case ExposureInfo::MERGE_SET:
      return set(info->set_index, info->set_size, "set_index of set_size");
    case ExposureInfo::MERGE_GROUP:
      return MergeTag::group();
    case ExposureInfo::MERGE_NONE:
      return MergeTag::none();
    case ExposureInfo::MERGE_LOST: {
      const MergeTag place = set(info->set_index, info->set_size, "set_index of set_size");
      return MergeTag::lost(place.index, place.size);
    }
    case ExposureInfo::MERGE_BY_MODE:
    default:
      if (info->mode == ExposureInfo::MODE_BRACKET) {
        return set(info->cycle_index, info->n_exposures, "cycle_index of n_exposures");
      }
      return info->mode == ExposureInfo::MODE_PROBE ? MergeTag::none() : MergeTag::group();
  }
}

void attachValidMask(const hdr_stereo::stereo::ValidMask& mask, hdr_stereo::DisparityStats* stats) {
  stats->mask_width = static_cast<uint32_t>(mask.width);
  stats->mask_height = static_cast<uint32_t>(mask.height);
  stats->valid_mask = mask.bits;
}

std::optional<hdr_stereo::stereo::ValidMask> validMaskOf(const hdr_stereo::DisparityStats& stats,
                                                         std::string* error) {
  if (stats.mask_width == 0 && stats.mask_height == 0 && stats.valid_mask.empty()) {
    return std::nullopt;
  }
  const size_t bytes = hdr_stereo::stereo::validMaskBytes(static_cast<int>(stats.mask_width),
                                                          static_cast<int>(stats.mask_height));
  if (stats.mask_width == 0 || stats.mask_height == 0 || stats.mask_width > 65536 ||
      stats.mask_height > 65536 || stats.valid_mask.size() != bytes) {
    if (error) {
      *error = "DisparityStats valid_mask has " + std::to_string(stats.valid_mask.size()) +
               " bytes for mask_width x mask_height = " + std::to_string(stats.mask_width) + "x" +
               std::to_string(stats.mask_height) + " (needs " + std::to_string(bytes) + ")";
    }
    return std::nullopt;
  }
  hdr_stereo::stereo::ValidMask mask;
  mask.width = static_cast<int>(stats.mask_width);
  mask.height = static_cast<int>(stats.mask_height);
  mask.bits = stats.valid_mask;
  return mask;
}

std::string exposureInfoError(const hdr_stereo::ExposureInfo& info) {
  const std::pair<const char*, double> settings[] = {
      {"commanded_setting", info.commanded_setting},
      {"effective_setting", info.effective_setting},
      {"right_effective_setting", info.right_effective_setting},
      {"limit_min", info.limit_min},
      {"limit_max", info.limit_max}};
  for (const auto& [name, value] : settings) {
    if (!(value >= 0.0 && value <= 100.0)) {
      std::ostringstream error;
      error << name << " = " << value << " is outside [0, 100]";
      return error.str();
    }
  }
  const std::pair<const char*, double> finite[] = {{"shutter_s", info.shutter_s},
                                                   {"gain_db", info.gain_db},
                                                   {"response_delay_s", info.response_delay_s}};
  for (const auto& [name, value] : finite) {
    if (!std::isfinite(value)) {
      std::ostringstream error;
      error << name << " = " << value << " is not finite";
      return error.str();
    }
  }
  if (info.transition > hdr_stereo::ExposureInfo::TRANSITION_NOT_AS_LABELLED) {
    return "transition = " + std::to_string(info.transition) + " is not one of 0, 1, 2, 3";
  }
  return "";
}

}  // namespace hdr_stereo_ros
