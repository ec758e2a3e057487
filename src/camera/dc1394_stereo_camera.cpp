#include "hdr_stereo/camera/dc1394_stereo_camera.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace hdr_stereo {
namespace camera {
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
    : options_(options),
      bus_(std::move(bus)),
      clock_(std::move(clock)),
      sleep_(std::move(sleep)),
      history_(options.shutter_delay_frames, options.gain_delay_frames) {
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
  return dc1394CaptureTimeout(frame_period_s_, range_.shutter_max_s);
}

std::string Dc1394StereoCamera::describe(size_t camera) const {
  const Dc1394Device& device = *cameras_[camera].device;
  return describeDc1394Camera(*bus_, device.guid(), cameras_[camera].eye, device.model());
}

void Dc1394StereoCamera::commandExposure(const Exposure& exposure) {
  wanted_ = exposure;
  if (!isOpen() || measurement_) return;  // applied when the camera opens, or measured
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
  history_.clear();  // the cameras choose: unknown from here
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
  last_stamp_s_.reset();
  history_.clear();
  if (wanted_) {
    if (!applyCommand(error)) return closeAgain();  // the error names the camera
  } else {
    std::string failure;
    if (!readDc1394Exposure(*cameras_[0].device, features_[0], &applied_, &failure,
                            &applied_raw_)) {
      return fail(0, failure);
    }
  }
  // Set before capture starts: in force from the first frame.
  history_.start(applied_, applied_raw_);
  if (camera_auto_) {
    std::string refused;  // kept in status(); the cameras stay open in manual
    switchToCameraAuto(&refused);
  }
  measurement_.reset();
  if (options_.measure_response_delay && !delay_measured_ && !camera_auto_) {
    delay_measured_ = true;  // once: the delays are the camera's, not the scene's
    const int longest = std::max(options_.shutter_delay_frames, options_.gain_delay_frames);
    measurement_.emplace(applied_, range_, std::min(30, 2 * longest + 4));
    if (!applyExposure(measurement_->start(), error)) return closeAgain();
    history_.start(applied_, applied_raw_);
  }
  size_t failed = 0;
  std::string failure;
  if (!startDc1394Capture(cameras_, options_.dma_buffers, &failed, &failure)) {
    return fail(failed, failure);
  }
  return true;
}

bool Dc1394StereoCamera::measureDelay(const cv::Mat& left, std::string* error) {
  const auto next = measurement_->onFrame(cv::mean(left)[0]);
  if (next && !applyExposure(*next, error)) return false;
  if (!measurement_->done()) return true;
  status_.delay_measurement = measurement_->note();
  status_.shutter_delay_frames =
      measurement_->shutterDelayFrames().value_or(options_.shutter_delay_frames);
  status_.gain_delay_frames = measurement_->gainDelayFrames().value_or(options_.gain_delay_frames);
  status_.delays_measured =
      measurement_->shutterDelayFrames().has_value() && measurement_->gainDelayFrames().has_value();
  history_.setDelays(status_.shutter_delay_frames, status_.gain_delay_frames);
  measurement_.reset();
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
    if (ok) {
      ok = applyDc1394Exposure(device, features_[i], clamped, &applied, &mismatch, &failure, &raw);
    }
    if (!ok) {
      *error = describe(i) + ": " + failure;
      return false;
    }
    if (!mismatch.empty()) {
      ++status_.exposure_mismatches;
      status_.last_exposure_mismatch = describe(i) + ": " + mismatch;
    }
    if (i == 0) {  // what the left eye holds, read back
      applied_ = applied;
      applied_raw_ = raw;
    }
  }
  camera_auto_ = false;
  // Counted from the last frame delivered; before the first, in force from the start.
  if (last_stamp_s_) {
    history_.command(*last_stamp_s_, applied_, applied_raw_);
  } else {
    history_.start(applied_, applied_raw_);
  }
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
  cv::Mat left, right;
  if (!decode(frames.images, &left, &right, &failure)) return fail(failure);
  recovery_->captureSucceeded();
  width_ = left.cols;
  height_ = left.rows;
  frame->left = left;
  frame->right = right;
  frame->stamp_s = frames.images[0].stamp_s;
  frame->sequence = sequence_++;
  // The camera's auto, or delays being measured: not known.
  frame->true_exposure =
      camera_auto_ || measurement_
          ? std::nullopt
          : history_.at(frame->stamp_s, frame_period_s_,
                        embeddedDc1394Exposure(frames.images[0], cameras_[0].format));
  frame->world_from_camera.reset();
  last_stamp_s_ = frame->stamp_s;
  if (measurement_ && !measureDelay(left, &failure)) command_error_ = failure;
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

}  // namespace camera
}  // namespace hdr_stereo
