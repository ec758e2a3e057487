#pragma once

// The exposure limits [Emin, Emax] between which the cycle runs, on the
// exposure space's scale [0, 100].

#include "hdr_stereo/exposure/exposure_space.h"

namespace hdr_stereo::exposure {

struct ExposureLimits {
  double min = kMinSetting;
  double max = kMaxSetting;
};

}  // namespace hdr_stereo::exposure
