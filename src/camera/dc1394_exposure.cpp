#include "hdr_stereo/camera/dc1394_exposure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hdr_stereo::camera {
namespace {

std::string failed(Dc1394Feature feature, const Dc1394Result& result) {
  return std::string(dc1394FeatureName(feature)) + ": " + result.call + " failed: " + result.text;
}

bool setUpFeature(Dc1394Device& device, Dc1394Feature feature, double raw_unit_min,
                  double raw_unit_max, Dc1394FeatureControl* control, std::string* error) {
  Dc1394FeatureInfo info;
  Dc1394Result result = device.featureInfo(feature, &info);
  if (!result.ok()) {
    *error = failed(feature, result);
    return false;
  }
  if (!info.available || !info.manual_capable) {
    *error = std::string(dc1394FeatureName(feature)) +
             (info.available ? " has no manual mode" : " is not fitted") +
             " (dc1394_feature_get): the exposure cannot be commanded";
    return false;
  }
  result = device.setFeatureMode(feature, true);
  if (!result.ok()) {
    *error = failed(feature, result);
    return false;
  }
  control->feature = feature;
  control->auto_capable = info.auto_capable;
  control->raw_min = std::min(info.raw_min, info.raw_max);
  control->raw_max = std::max(info.raw_min, info.raw_max);
  control->absolute = info.absolute_capable && info.absolute_max > info.absolute_min;
  if (control->absolute) {
    result = device.setAbsoluteControl(feature, true);
    // A camera that refuses absolute control is still usable through raw values.
    control->absolute = result.ok();
  }
  if (control->absolute) {
    control->unit_min = info.absolute_min;
    control->unit_max = info.absolute_max;
  } else {
    if (info.absolute_capable) device.setAbsoluteControl(feature, false);
    control->unit_min = raw_unit_min;
    control->unit_max = raw_unit_max;
  }
  return true;
}

}  // namespace

const char* dc1394FeatureName(Dc1394Feature feature) {
  switch (feature) {
    case Dc1394Feature::kShutter:
      return "SHUTTER";
    case Dc1394Feature::kGain:
      return "GAIN";
    case Dc1394Feature::kIris:
      return "IRIS";
    case Dc1394Feature::kExposure:
      return "EXPOSURE";
    case Dc1394Feature::kGamma:
      return "GAMMA";
    case Dc1394Feature::kBrightness:
      return "BRIGHTNESS";
    case Dc1394Feature::kWhiteBalance:
      return "WHITE_BALANCE";
    case Dc1394Feature::kSharpness:
      return "SHARPNESS";
    case Dc1394Feature::kFrameRate:
      return "FRAME_RATE";
  }
  return "(unknown feature)";
}

double Dc1394FeatureControl::clamp(double units) const {
  return std::min(std::max(units, unit_min), unit_max);
}

uint32_t Dc1394FeatureControl::toRaw(double units) const {
  if (raw_max == raw_min || unit_max <= unit_min) return raw_min;
  const double fraction = (clamp(units) - unit_min) / (unit_max - unit_min);
  const double raw = std::rint(raw_min + fraction * (static_cast<double>(raw_max) - raw_min));
  return static_cast<uint32_t>(std::min<double>(std::max<double>(raw, raw_min), raw_max));
}

double Dc1394FeatureControl::fromRaw(uint32_t raw) const {
  if (raw_max == raw_min) return unit_min;
  const uint32_t clamped = std::min(std::max(raw, raw_min), raw_max);
  return unit_min + (unit_max - unit_min) * (static_cast<double>(clamped) - raw_min) /
                        (static_cast<double>(raw_max) - raw_min);
}

double Dc1394FeatureControl::step() const {
  return (unit_max - unit_min) / std::max<double>(1.0, static_cast<double>(raw_max) - raw_min);
}

bool setUpDc1394Exposure(Dc1394Device& device, const Dc1394Options& options, double frame_period_s,
                         Dc1394ExposureFeatures* features, std::string* error) {
  const double shutter_max =
      options.raw_shutter_max_s > 0.0 ? options.raw_shutter_max_s : frame_period_s;
  if (!setUpFeature(device, Dc1394Feature::kShutter, options.raw_shutter_min_s, shutter_max,
                    &features->shutter, error) ||
      !setUpFeature(device, Dc1394Feature::kGain, options.raw_gain_min_db, options.raw_gain_max_db,
                    &features->gain, error)) {
    return false;
  }
  // IRIS where fitted: manual, at whatever aperture the operator set.
  Dc1394FeatureInfo iris;
  const Dc1394Result result = device.featureInfo(Dc1394Feature::kIris, &iris);
  features->iris_fitted = result.ok() && iris.available && iris.manual_capable;
  if (features->iris_fitted) {
    const Dc1394Result manual = device.setFeatureMode(Dc1394Feature::kIris, true);
    if (!manual.ok()) {
      *error = failed(Dc1394Feature::kIris, manual);
      return false;
    }
  }
  return true;
}

namespace {

bool readBack(Dc1394Device& device, const Dc1394FeatureControl& control, double* units,
              uint32_t* raw, std::string* error) {
  Dc1394Result read;
  if (control.absolute) {
    read = device.absoluteValue(control.feature, units);
  } else {
    read = device.rawValue(control.feature, raw);
    if (read.ok()) *units = control.fromRaw(*raw);
  }
  if (!read.ok()) *error = failed(control.feature, read);
  return read.ok();
}

std::string units(const Dc1394FeatureControl& control, double value) {
  char text[48];
  if (control.feature == Dc1394Feature::kShutter) {
    std::snprintf(text, sizeof(text), "%.6g s", value);
  } else {
    std::snprintf(text, sizeof(text), "%.4g dB", value);
  }
  return text;
}

}  // namespace

namespace {

// The register value a feature holds: the one written for raw control, read
// back for absolute control (unset when the camera cannot say).
std::optional<uint32_t> heldRaw(Dc1394Device& device, const Dc1394FeatureControl& control,
                                std::optional<uint32_t> raw) {
  if (!control.absolute) return raw;
  uint32_t value = 0;
  if (!device.rawValue(control.feature, &value).ok()) return std::nullopt;
  return value;
}

void setRaw(std::optional<Dc1394RawExposure>* raw, std::optional<uint32_t> shutter,
            std::optional<uint32_t> gain) {
  if (raw == nullptr) return;
  raw->reset();
  if (shutter && gain) *raw = Dc1394RawExposure{*shutter, *gain};
}

}  // namespace

bool applyDc1394Exposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                         const Exposure& exposure, Exposure* applied, std::string* mismatch,
                         std::string* error, std::optional<Dc1394RawExposure>* raw,
                         const std::function<void(Dc1394Feature)>& written_callback) {
  mismatch->clear();
  std::optional<uint32_t> shutter_raw, gain_raw;
  auto apply = [&](const Dc1394FeatureControl& control, double wanted, double* result,
                   std::optional<uint32_t>* held) {
    Dc1394Result written;
    double value = 0.0;
    uint32_t raw_written = 0;
    if (control.absolute) {
      value = control.clamp(wanted);
      written = device.setAbsoluteValue(control.feature, value);
    } else {
      raw_written = control.toRaw(wanted);
      value = control.fromRaw(raw_written);
      written = device.setRawValue(control.feature, raw_written);
    }
    if (!written.ok()) {
      *error = failed(control.feature, written);
      return false;
    }
    uint32_t held_raw = 0;
    if (!readBack(device, control, result, &held_raw, error)) return false;
    const bool taken = control.absolute ? std::abs(*result - value) <= 1.5 * control.step() + 1e-12
                                        : held_raw == raw_written;
    if (!taken) {
      *mismatch += std::string(mismatch->empty() ? "" : "; ") + dc1394FeatureName(control.feature) +
                   ": wrote " + units(control, value) + ", the camera holds " +
                   units(control, *result) + " (the write was reported as done)";
    }
    *held = heldRaw(device, control, held_raw);
    if (written_callback) written_callback(control.feature);
    return true;
  };
  const bool ok = apply(features.shutter, exposure.shutter_s, &applied->shutter_s, &shutter_raw) &&
                  apply(features.gain, exposure.gain_db, &applied->gain_db, &gain_raw);
  setRaw(raw, shutter_raw, gain_raw);
  return ok;
}

bool readDc1394Exposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                        Exposure* exposure, std::string* error,
                        std::optional<Dc1394RawExposure>* raw) {
  uint32_t shutter_raw = 0, gain_raw = 0;
  if (!readBack(device, features.shutter, &exposure->shutter_s, &shutter_raw, error) ||
      !readBack(device, features.gain, &exposure->gain_db, &gain_raw, error)) {
    return false;
  }
  setRaw(raw, heldRaw(device, features.shutter, shutter_raw),
         heldRaw(device, features.gain, gain_raw));
  return true;
}

bool setDc1394AutoExposure(Dc1394Device& device, const Dc1394ExposureFeatures& features,
                           std::string* error) {
  for (const auto* control : {&features.shutter, &features.gain}) {
    if (!control->auto_capable) {
      *error = std::string(dc1394FeatureName(control->feature)) +
               " has no auto mode (dc1394_feature_get): the camera cannot run its own auto "
               "exposure";
      return false;
    }
  }
  for (const Dc1394Feature feature : {Dc1394Feature::kShutter, Dc1394Feature::kGain}) {
    const Dc1394Result result = device.setFeatureMode(feature, false);
    if (!result.ok()) {
      *error = failed(feature, result);
      return false;
    }
  }
  return true;
}

void Dc1394ExposureHistory::start(const Exposure& exposure,
                                  const std::optional<Dc1394RawExposure>& raw) {
  entries_.clear();
  const double always = -std::numeric_limits<double>::infinity();
  entries_.push_back({always, always, exposure, raw});
}

void Dc1394ExposureHistory::command(double after_shutter_s, double after_gain_s,
                                    const Exposure& applied,
                                    const std::optional<Dc1394RawExposure>& raw) {
  entries_.push_back({after_shutter_s, after_gain_s, applied, raw});
  while (entries_.size() > kKept) entries_.pop_front();
}

std::optional<Exposure> Dc1394ExposureHistory::at(
    double stamp_s, double frame_period_s, const std::optional<Dc1394RawExposure>& embedded) {
  // Frames since the frame a command's write followed, counted on the stamps.
  auto frames = [&](double after_s) {
    if (std::isinf(after_s)) return std::numeric_limits<long>::max();
    return std::lround((stamp_s - after_s) / frame_period_s);
  };
  std::optional<double> shutter, gain;
  if (embedded) {
    // The newest command that set the registers the frame carries.
    for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
      if (!it->raw) continue;
      // Not before the frame after the write.
      if (!shutter && frames(it->after_shutter_s) >= 1 && it->raw->shutter == embedded->shutter) {
        shutter = it->exposure.shutter_s;
      }
      if (!gain && frames(it->after_gain_s) >= 1 && it->raw->gain == embedded->gain) {
        gain = it->exposure.gain_db;
      }
    }
  }
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
    if (!shutter && frames(it->after_shutter_s) >= shutter_delay_) shutter = it->exposure.shutter_s;
    if (!gain && frames(it->after_gain_s) >= gain_delay_) gain = it->exposure.gain_db;
  }
  if (!shutter || !gain) return std::nullopt;
  return Exposure{*shutter, *gain};
}

ExposureRange dc1394ExposureRange(const std::vector<Dc1394ExposureFeatures>& cameras) {
  ExposureRange range;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const auto& s = cameras[i].shutter;
    const auto& g = cameras[i].gain;
    if (i == 0) {
      range = {s.unit_min, s.unit_max, g.unit_min, g.unit_max,
               s.raw_min,  s.raw_max,  g.raw_min,  g.raw_max};
      continue;
    }
    range.shutter_min_s = std::max(range.shutter_min_s, s.unit_min);
    range.shutter_max_s = std::min(range.shutter_max_s, s.unit_max);
    range.gain_min_db = std::max(range.gain_min_db, g.unit_min);
    range.gain_max_db = std::min(range.gain_max_db, g.unit_max);
    range.shutter_raw_min = std::max(range.shutter_raw_min, s.raw_min);
    range.shutter_raw_max = std::min(range.shutter_raw_max, s.raw_max);
    range.gain_raw_min = std::max(range.gain_raw_min, g.raw_min);
    range.gain_raw_max = std::min(range.gain_raw_max, g.raw_max);
  }
  // Disjoint ranges (mismatched cameras) collapse to their upper bound's side.
  range.shutter_max_s = std::max(range.shutter_max_s, range.shutter_min_s);
  range.gain_max_db = std::max(range.gain_max_db, range.gain_min_db);
  range.shutter_raw_max = std::max(range.shutter_raw_max, range.shutter_raw_min);
  range.gain_raw_max = std::max(range.gain_raw_max, range.gain_raw_min);
  return range;
}

ExposureRange configuredDc1394ExposureRange(const Dc1394Options& options, double frame_period_s) {
  ExposureRange range;
  range.shutter_min_s = options.raw_shutter_min_s;
  range.shutter_max_s =
      options.raw_shutter_max_s > 0.0 ? options.raw_shutter_max_s : frame_period_s;
  range.gain_min_db = options.raw_gain_min_db;
  range.gain_max_db = options.raw_gain_max_db;
  return range;
}

Exposure clampExposure(const Exposure& exposure, const ExposureRange& range) {
  Exposure clamped;
  clamped.shutter_s =
      std::min(std::max(exposure.shutter_s, range.shutter_min_s), range.shutter_max_s);
  clamped.gain_db = std::min(std::max(exposure.gain_db, range.gain_min_db), range.gain_max_db);
  return clamped;
}

}  // namespace hdr_stereo::camera
