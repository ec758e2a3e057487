#include "hdr_stereo/camera/dc1394_stereo_camera.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace hdr_stereo::camera {
namespace {

// Image size a video mode implies before the camera says: "640x480_mono8" or
// the Format7 ROI; 0 when only the camera knows (full-sensor Format7).
void nominalSize(const Dc1394Options& options, int* width, int* height) {
  *width = *height = 0;
  if (options.video_mode.rfind("format7_", 0) == 0) {
    *width = options.format7_roi.width;
    *height = options.format7_roi.height;
  } else if (std::sscanf(options.video_mode.c_str(), "%dx%d", width, height) != 2) {
    *width = *height = 0;
  }
}

std::string sizeOf(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

}  // namespace

Dc1394StereoCamera::Dc1394StereoCamera(const Dc1394Options& options, std::unique_ptr<Dc1394Bus> bus,
                                       Clock clock, Sleep sleep)
    : options_(options), bus_(std::move(bus)), clock_(std::move(clock)), sleep_(std::move(sleep)) {
  const std::string error = options_.validate();
  if (!error.empty()) throw std::invalid_argument("dc1394 backend: " + error);
  if (!bus_ || !clock_ || !sleep_) {
    throw std::invalid_argument("dc1394 backend: needs a bus, a clock and a sleep function");
  }
  nominalSize(options_, &width_, &height_);
  frame_period_s_ = 1.0 / options_.frame_rate;
  range_ = configuredDc1394ExposureRange(options_, frame_period_s_);
  status_.shutter_delay_frames = options_.shutter_delay_frames;
  status_.gain_delay_frames = options_.gain_delay_frames;
  delays_.assign(options_.interleaved ? 1 : 2,
                 {options_.shutter_delay_frames, options_.gain_delay_frames});
  recovery_.emplace(options_.max_consecutive_failures, options_.retry_period_s, clock_, sleep_);
}

Dc1394StereoCamera::~Dc1394StereoCamera() {
  closeCameras();
  bus_->close();
}

StereoCameraModel Dc1394StereoCamera::model() const {
  if (options_.model) return *options_.model;
  return StereoCameraModel::reference(width_ > 0 ? width_ : 640, height_ > 0 ? height_ : 480);
}

ExposureRange Dc1394StereoCamera::exposureRange() const {
  return range_;
}

double Dc1394StereoCamera::framePeriod() const {
  return frame_period_s_;
}

double Dc1394StereoCamera::captureTimeout() const {
  const double timeout = dc1394CaptureTimeout(frame_period_s_, range_.shutter_max_s);
  // Triggered: the edges set the period, unknown until measured; until then
  // a trigger slower than frame_rate (down to 1 Hz) must not time out.
  if (options_.external_trigger && !measured_period_.period()) return std::max(timeout, 2.0);
  return timeout;
}

double Dc1394StereoCamera::transferTime() const {
  // Format7: one packet a cycle; the standard modes spread a frame over its period.
  if (!cameras_.empty() && cameras_[0].packets) {
    return static_cast<double>(cameras_[0].packets->packets_per_frame) / kDc1394CyclesPerSecond;
  }
  return frame_period_s_;
}

std::optional<double> Dc1394StereoCamera::followedStamp(size_t camera) const {
  const auto& last = eyes_[camera].last_stamp_s;
  if (!last) return std::nullopt;
  // Frames the camera took since the last one delivered are in its ring (or
  // lost): a write now follows the newest of them, not the one delivered.
  const double since = clock_() - *last;
  const double frames = std::max(0.0, std::floor(since / frame_period_s_ + 1e-6));
  return *last + frames * frame_period_s_;
}

std::string Dc1394StereoCamera::describe(size_t camera) const {
  const Dc1394Device& device = *cameras_[camera].device;
  return describeDc1394Camera(*bus_, device.guid(), cameras_[camera].eye, device.model());
}

void Dc1394StereoCamera::commandExposure(const Exposure& exposure) {
  wanted_ = exposure;
  if (!isOpen() || measuring_) return;  // applied when the camera opens, or measured
  std::string error;
  if (!applyCommand(&error)) command_error_ = error;
}

bool Dc1394StereoCamera::setCameraAutoExposure(std::string* error) {
  camera_auto_ = true;
  if (!isOpen()) return true;  // switched when the camera opens
  return switchToCameraAuto(error);
}

bool Dc1394StereoCamera::switchToCameraAuto(std::string* error) {
  // Every camera must have both auto modes before any is switched, so that a
  // refusal leaves the pair as it was: open, in manual, at the last command.
  for (size_t i = 0; i < cameras_.size(); ++i) {
    for (const auto* control : {&features_[i].shutter, &features_[i].gain}) {
      if (!control->auto_capable) {
        camera_auto_ = false;
        *error = describe(i) + ": " + dc1394FeatureName(control->feature) +
                 " has no auto mode (dc1394_feature_get): exposure stays manual";
        status_.auto_exposure_error = *error;
        return false;
      }
    }
  }
  for (size_t i = 0; i < cameras_.size(); ++i) {
    std::string failure;
    if (!setDc1394AutoExposure(*cameras_[i].device, features_[i], &failure)) {
      *error = describe(i) + ": " + failure + "; exposure stays manual";
      status_.auto_exposure_error = *error;
      // Back to manual on every camera (applyCommand does so while camera_auto_).
      std::string ignored;
      if (wanted_) {
        applyCommand(&ignored);
      } else {
        for (auto& camera : cameras_) {
          camera.device->setFeatureMode(Dc1394Feature::kShutter, true);
          camera.device->setFeatureMode(Dc1394Feature::kGain, true);
        }
      }
      camera_auto_ = false;
      return false;
    }
  }
  status_.auto_exposure_error.clear();
  for (auto& eye : eyes_) eye.history.clear();  // the cameras choose: unknown from here
  return true;
}

bool Dc1394StereoCamera::grab(StereoFrame* frame, std::string* error) {
  if (!isOpen()) {
    if (!recovery_->openDue(framePeriod(), error)) return false;
    std::string failure;
    if (!recovery_->opened(tryOpen(&failure), failure, error)) return false;
  }
  return captureFrame(frame, error);
}

bool Dc1394StereoCamera::tryOpen(std::string* error) {
  closeCameras();
  bus_->close();  // a fresh libdc1394 context sees cameras plugged in since
  std::vector<Dc1394OpenCamera> cameras;
  if (!openDc1394Cameras(*bus_, options_, &cameras, error)) {
    bus_->close();
    return false;
  }
  cameras_ = std::move(cameras);
  auto closeAgain = [&] {
    closeCameras();
    bus_->close();
    return false;
  };
  auto fail = [&](size_t camera, const std::string& failure) {
    *error = describe(camera) + ": " + failure;
    return closeAgain();
  };
  // The rate the cameras really run at (Format7 follows the packet size when
  // FRAME_RATE cannot be set): the slowest one sets the period.
  double slowest_hz = 0.0;
  for (size_t i = 0; i < cameras_.size(); ++i) {
    double hz = 0.0;
    if (cameras_[i].device->frameRate(options_.video_mode, &hz).ok() && hz > 0.0) {
      slowest_hz = slowest_hz > 0.0 ? std::min(slowest_hz, hz) : hz;
    }
  }
  status_.frame_rate_hz = slowest_hz;
  status_.frame_rate_note.clear();
  status_.measured_period_s = 0.0;
  measured_period_.clear();
  status_.format7_packets = cameras_[0].packets ? cameras_[0].packets->describe() : "";
  frame_period_s_ = 1.0 / options_.frame_rate;
  if (slowest_hz > 0.0) {
    frame_period_s_ = 1.0 / slowest_hz;
    if (std::abs(slowest_hz - options_.frame_rate) > 0.01 * options_.frame_rate) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "asked for %.4g Hz, the camera runs at %.4g Hz (Format7: the packet size "
                    "sets the rate)",
                    options_.frame_rate, slowest_hz);
      status_.frame_rate_note = text;
    }
  }
  std::vector<Dc1394ExposureFeatures> features(cameras_.size());
  for (size_t i = 0; i < cameras_.size(); ++i) {
    std::string failure;
    if (!setUpDc1394Exposure(*cameras_[i].device, options_, frame_period_s_, &features[i],
                             &failure)) {
      return fail(i, failure);
    }
  }
  features_ = std::move(features);
  range_ = dc1394ExposureRange(features_);
  absolute_ = std::all_of(features_.begin(), features_.end(),
                          [](const auto& f) { return f.shutter.absolute && f.gain.absolute; });
  status_.little_endian = cameras_[0].format.little_endian;
  status_.embedded_exposure = cameras_[0].format.embedded_shutter_quadlet >= 0;
  status_.bayer = cameras_[0].format.bayer;
  command_error_.clear();
  eyes_.assign(cameras_.size(), Eye());
  for (size_t i = 0; i < eyes_.size(); ++i) {
    eyes_[i].history.setDelays(delays_[i].first, delays_[i].second);
  }
  if (wanted_) {
    if (!applyCommand(error)) return closeAgain();  // the error names the camera
  } else {
    for (size_t i = 0; i < cameras_.size(); ++i) {
      std::string failure;
      if (!readDc1394Exposure(*cameras_[i].device, features_[i], &eyes_[i].applied, &failure,
                              &eyes_[i].raw)) {
        return fail(i, failure);
      }
    }
  }
  // Set before capture starts: in force from the first frame.
  for (auto& eye : eyes_) eye.history.start(eye.applied, eye.raw);
  if (camera_auto_) {
    std::string refused;  // kept in status(); the cameras stay open in manual
    switchToCameraAuto(&refused);
  }
  measuring_ = false;
  if (options_.measure_response_delay && !delay_measured_ && !camera_auto_) {
    delay_measured_ = true;  // once: the delays are the camera's, not the scene's
    const int longest = std::max(options_.shutter_delay_frames, options_.gain_delay_frames);
    // One measurement for both eyes (the left paces it), each eye counted on its own.
    Dc1394DelayMeasurement measurement(eyes_[0].applied, range_, std::min(30, 2 * longest + 4),
                                       options_.interleaved ? 1 : 2);
    eyes_[0].measurement.emplace(measurement);
    measuring_ = true;
    if (!applyExposure(measurement.start(), error)) return closeAgain();
    for (auto& eye : eyes_) eye.history.start(eye.applied, eye.raw);
  }
  size_t failed = 0;
  std::string failure;
  if (!startDc1394Capture(cameras_, options_.dma_buffers, &failed, &failure)) {
    return fail(failed, failure);
  }
  return true;
}

bool Dc1394StereoCamera::measureDelay(const std::vector<Dc1394Image>& images, const cv::Mat& left,
                                      const cv::Mat& right, std::string* error) {
  Dc1394DelayMeasurement& measurement = *eyes_[0].measurement;
  std::vector<double> levels = {cv::mean(left)[0]};
  std::vector<double> stamps = {images[0].stamp_s};
  if (!options_.interleaved) {
    levels.push_back(cv::mean(right)[0]);
    stamps.push_back(images[1].stamp_s);
  }
  const auto next = measurement.onFrame(levels, stamps, frame_period_s_);
  if (next && !applyExposure(*next, error)) return false;
  if (!measurement.done()) return true;
  status_.delay_measurement = measurement.note();
  status_.delays_measured = true;
  status_.shutter_delay_frames = 0;
  status_.gain_delay_frames = 0;
  for (size_t i = 0; i < eyes_.size(); ++i) {
    const auto shutter = measurement.shutterDelayFrames(i);
    const auto gain = measurement.gainDelayFrames(i);
    status_.delays_measured = status_.delays_measured && shutter && gain;
    delays_[i] = {shutter.value_or(options_.shutter_delay_frames),
                  gain.value_or(options_.gain_delay_frames)};
    eyes_[i].history.setDelays(delays_[i].first, delays_[i].second);
    // The scheduler waits for the later eye.
    status_.shutter_delay_frames = std::max(status_.shutter_delay_frames, delays_[i].first);
    status_.gain_delay_frames = std::max(status_.gain_delay_frames, delays_[i].second);
  }
  eyes_[0].measurement.reset();
  measuring_ = false;
  return !wanted_ || applyCommand(error);  // what was commanded meanwhile
}

void Dc1394StereoCamera::closeCameras() {
  cameras_.clear();
  features_.clear();
}

bool Dc1394StereoCamera::applyCommand(std::string* error) {
  return applyExposure(*wanted_, error);
}

bool Dc1394StereoCamera::applyExposure(const Exposure& exposure, std::string* error) {
  const Exposure clamped = clampExposure(exposure, range_);
  for (size_t i = 0; i < cameras_.size(); ++i) {
    Dc1394Device& device = *cameras_[i].device;
    std::string failure;
    bool ok = true;
    if (camera_auto_) {
      for (const Dc1394Feature feature : {Dc1394Feature::kShutter, Dc1394Feature::kGain}) {
        const Dc1394Result manual = ok ? device.setFeatureMode(feature, true) : Dc1394Result();
        if (!manual.ok()) {
          failure = std::string(dc1394FeatureName(feature)) + ": " + manual.call +
                    " failed: " + manual.text;
          ok = false;
        }
      }
    }
    Exposure applied;
    std::string mismatch;
    std::optional<Dc1394RawExposure> raw;
    // Each write takes bus time: the frame a write follows is the newest
    // this camera took when that write was done, one for each feature.
    std::optional<double> after_shutter, after_gain;
    auto written = [&](Dc1394Feature feature) {
      (feature == Dc1394Feature::kShutter ? after_shutter : after_gain) = followedStamp(i);
    };
    if (ok) {
      ok = applyDc1394Exposure(device, features_[i], clamped, &applied, &mismatch, &failure, &raw,
                               written);
    }
    if (!ok) {
      *error = describe(i) + ": " + failure;
      return false;
    }
    if (!mismatch.empty()) {
      ++status_.exposure_mismatches;
      status_.last_exposure_mismatch = describe(i) + ": " + mismatch;
    }
    // What this camera holds, read back, counted from the newest frame it
    // took before each write (frames already in the ring are from before
    // it); before its first frame, in force from the start.
    Eye& eye = eyes_[i];
    eye.applied = applied;
    eye.raw = raw;
    if (after_shutter && after_gain) {
      eye.history.command(*after_shutter, *after_gain, applied, raw);
      if (measuring_ && eyes_[0].measurement) {
        eyes_[0].measurement->commanded(i, *after_shutter, *after_gain);
      }
    } else {
      eye.history.start(applied, raw);
    }
  }
  camera_auto_ = false;
  return true;
}

bool Dc1394StereoCamera::decode(const std::vector<Dc1394Image>& images, cv::Mat* left,
                                cv::Mat* right, std::string* error) const {
  std::string failure;
  if (options_.interleaved) {
    cv::Mat high, low;
    if (!splitDc1394Stereo(images[0], cameras_[0].format, &high, &low, &failure)) {
      *error = describe(0) + ": " + failure;
      return false;
    }
    *left = options_.interleaved_first_is_left ? high : low;
    *right = options_.interleaved_first_is_left ? low : high;
    return true;
  }
  cv::Mat* eyes[] = {left, right};
  for (size_t i = 0; i < 2; ++i) {
    if (!decodeDc1394Grey(images[i], cameras_[i].format, eyes[i], &failure)) {
      *error = describe(i) + ": " + failure;
      return false;
    }
  }
  if (left->size() != right->size()) {
    *error = "left frame " + sizeOf(*left) + " from " +
             formatDc1394Guid(cameras_[0].device->guid()) + " and right frame " + sizeOf(*right) +
             " from " + formatDc1394Guid(cameras_[1].device->guid()) +
             " differ in size: set both to the same video mode and ROI";
    return false;
  }
  return true;
}

bool Dc1394StereoCamera::captureFrame(StereoFrame* frame, std::string* error) {
  auto fail = [&](const std::string& what) {
    if (recovery_->captureFailed(what, error)) {
      closeCameras();
      bus_->close();
      status_.reopens = recovery_->reopens();
      status_.last_reopen_cause = recovery_->lastReopenCause();
    }
    return false;
  };
  if (!command_error_.empty()) {
    const std::string failure = command_error_;
    command_error_.clear();
    return fail(failure);
  }
  Dc1394Frames frames;
  size_t failed = 0;
  std::string failure;
  if (!dequeueDc1394Frames(cameras_, frame_period_s_, captureTimeout(), options_.dma_buffers + 2,
                           &frames, &failed, &failure)) {
    status_.frames_dropped += static_cast<uint64_t>(frames.dropped);
    return fail(describe(failed) + ": " + failure);
  }
  status_.frames_dropped += static_cast<uint64_t>(frames.dropped);
  if (!checkFrameCounters(frames.images, &failure)) return fail(failure);
  cv::Mat left, right;
  if (!decode(frames.images, &left, &right, &failure)) return fail(failure);
  recovery_->captureSucceeded();
  width_ = left.cols;
  height_ = left.rows;
  const auto& images = frames.images;
  frame->left = left;
  frame->right = right;
  frame->stamp_s = images[0].stamp_s;
  frame->sequence = sequence_++;
  frame->eye_offset_s = images.size() > 1 ? images[1].stamp_s - images[0].stamp_s : 0.0;
  status_.eye_offset_s = frame->eye_offset_s;
  // Frames newer than this one already waiting in the ring (juju's
  // frames_behind is always 0): the time since its first packet came, less
  // the time it took to send, in periods.
  const double since_taken = clock_() - images[0].stamp_s - transferTime();
  const int newer = static_cast<int>(std::floor(since_taken / frame_period_s_ + 1e-6));
  status_.frames_behind = std::max({0, images[0].frames_behind, newer});
  // The period the frames really come at (a trigger's, a sensor's limit).
  measured_period_.add(images[0].stamp_s, status_.frames_behind == 0);
  if (const auto period = measured_period_.period()) {
    status_.measured_period_s = *period;
    if (std::abs(*period - frame_period_s_) > 0.02 * frame_period_s_) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "the frames come every %.4g ms (%s), not every %.4g ms: counting on that",
                    *period * 1e3, options_.external_trigger ? "the trigger" : "measured",
                    frame_period_s_ * 1e3);
      status_.frame_rate_note = text;
      frame_period_s_ = *period;
    }
  }
  // The camera's auto, or delays being measured: not known. Each eye by its
  // own camera's writes, delays and embedded registers.
  auto exposureOf = [&](size_t i) -> std::optional<Exposure> {
    if (camera_auto_ || measuring_) return std::nullopt;
    // Triggered: the period is the trigger's, unknown until measured.
    if (options_.external_trigger && !measured_period_.period()) return std::nullopt;
    return eyes_[i].history.at(images[i].stamp_s, frame_period_s_,
                               embeddedDc1394Exposure(images[i], cameras_[i].format));
  };
  frame->true_exposure = exposureOf(0);
  frame->true_exposure_right.reset();
  if (images.size() > 1) frame->true_exposure_right = exposureOf(1);
  // Reported where the camera embeds the registers the frame was taken
  // with; else inferred from the writes and the delays, which a command
  // landing late in a frame or eyes out of phase make wrong.
  const auto reported = [&](size_t i) {
    return i < images.size() && cameras_[i].format.embedded_shutter_quadlet >= 0 &&
           cameras_[i].format.embedded_gain_quadlet >= 0 &&
           embeddedDc1394Exposure(images[i], cameras_[i].format).has_value();
  };
  // One camera's two eyes (interleaved) are one exposure: never apart, so
  // as good as reported for telling them apart.
  frame->left_exposure_reported = images.size() == 1 || reported(0);
  frame->right_exposure_reported = images.size() == 1 || reported(1);
  frame->world_from_camera.reset();
  for (size_t i = 0; i < images.size(); ++i) eyes_[i].last_stamp_s = images[i].stamp_s;
  if (measuring_ && !measureDelay(images, left, right, &failure)) command_error_ = failure;
  return true;
}

bool Dc1394StereoCamera::checkFrameCounters(const std::vector<Dc1394Image>& images,
                                            std::string* failure) {
  // A lost packet shifts the frame's bytes (juju implements no
  // capture_is_frame_corrupt): the embedded counter then disagrees with the
  // frames the stamps say passed. Checked once the period is measured.
  const auto period = measured_period_.period();
  std::vector<std::optional<uint32_t>> counters(images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    counters[i] = embeddedDc1394FrameCounter(images[i], cameras_[i].format);
    const Eye& eye = eyes_[i];
    if (!counters[i] || !eye.last_counter || !eye.last_stamp_s || !period) continue;
    const long passed = std::lround((images[i].stamp_s - *eye.last_stamp_s) / *period);
    const uint32_t expected = *eye.last_counter + static_cast<uint32_t>(passed);
    if (*counters[i] != expected) {
      ++status_.corrupt_frames;
      *failure = describe(i) + ": frame corrupt: embedded frame counter " +
                 std::to_string(*counters[i]) + " where its stamp says " +
                 std::to_string(expected) + " (packets lost: its bytes are shifted)";
      status_.last_corrupt_frame = *failure;
      return false;
    }
  }
  for (size_t i = 0; i < images.size(); ++i) eyes_[i].last_counter = counters[i];
  return true;
}

std::unique_ptr<StereoCamera> makeDc1394StereoCamera(const Dc1394Options& options) {
  auto clock = [] {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  auto sleep = [](double s) {
    if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
  };
  return std::make_unique<Dc1394StereoCamera>(options, makeLibdc1394Bus(), clock, sleep);
}

}  // namespace hdr_stereo::camera
