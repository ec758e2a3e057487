#pragma once

// The exposure cycle: the order in which the nE settings between the limits
// are commanded, one per frame (paper, section IV-B).
// - ramp up-ramp down (default): E0 .. E(nE-1), E(nE-1) .. E0; no large step,
//   and each half period is a full set, so a 25 Hz camera with nE = 5 yields a
//   full set at 5 Hz;
// - saw-tooth: E0 .. E(nE-1), then back to E0 in one step;
// - sinusoidal: the ramp's order, but the settings are a sine sampled at nE
//   evenly spaced phases from trough to crest, so they bunch near the limits.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/exposure/exposure_limits.h"

namespace hdr_stereo::exposure {

enum class CyclePatternType { kRampUpDown, kSawTooth, kSine };

// The names of cfg/Camera.cfg's pattern.
inline constexpr std::array kCyclePatternNames{
    common::EnumName<CyclePatternType>{CyclePatternType::kRampUpDown, "ramp"},
    common::EnumName<CyclePatternType>{CyclePatternType::kSawTooth, "sawtooth"},
    common::EnumName<CyclePatternType>{CyclePatternType::kSine, "sine"},
};

// The pattern of a kCyclePatternNames name; empty if unknown.
std::optional<CyclePatternType> parseCyclePattern(const std::string& name);
std::string cyclePatternName(CyclePatternType type);

class CyclePattern {
 public:
  // Throws std::invalid_argument if n_exposures < 1.
  CyclePattern(CyclePatternType type, int n_exposures);

  CyclePatternType type() const { return type_; }
  int nExposures() const { return n_exposures_; }
  // Frames in one period of the pattern.
  int period() const;
  // Index in [0, nE) of the setting commanded at cycle step `step`.
  int index(uint64_t step) const;
  // Position of `step` in its set: every nE steps from a multiple of nE are a
  // full set of the nE settings (each half of a ramp, each saw-tooth).
  int position(uint64_t step) const { return static_cast<int>(step % n_exposures_); }
  // The nE settings in [limits.min, limits.max], ascending.
  std::vector<double> settings(const ExposureLimits& limits) const;
  // The setting of `index` between the limits.
  double setting(int index, const ExposureLimits& limits) const;

 private:
  CyclePatternType type_;
  int n_exposures_;
};

}  // namespace hdr_stereo::exposure
