#pragma once

// The grey level an auto exposure loop meters a frame at (what
// GreyWorldController::next takes as the mean level), as cameras offer it:
// the whole frame averaged, or centre-weighted, the classic camera mode in
// which the middle of the picture, where the subject usually is, counts most.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "hdr_stereo/common/enum_names.h"

namespace hdr_stereo::exposure {

enum class Metering { kAverage, kCentreWeighted };

// The names of cfg/Camera.cfg's auto_metering.
inline constexpr std::array kMeteringNames{
    common::EnumName<Metering>{Metering::kAverage, "average"},
    common::EnumName<Metering>{Metering::kCentreWeighted, "centre_weighted"},
};

// The metering of a kMeteringNames name; empty if unknown.
std::optional<Metering> parseMetering(const std::string& name);
std::string meteringName(Metering metering);

// Centre-weighted: this share of the weight on the central ellipse (half the
// frame's width and height across, a fifth of its area), the rest on the whole
// frame, as a camera's centre-weighted average weighs its centre circle
// (about 60-80% there). A convention of the metering mode, not of a scene.
inline constexpr double kCentreWeight = 0.75;

// The metered level of an 8-bit grey frame (`step` bytes a row), as a
// fraction of full scale; 0 for an empty frame.
double meteredLevel(const uint8_t* data, int width, int height, size_t step, Metering metering);

}  // namespace hdr_stereo::exposure
