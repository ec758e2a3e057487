#include "hdr_stereo/camera/dc1394_stereo_camera.h"

#include <algorithm>
#include <chrono>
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

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", s);
  return text;
}

std::string sizeOf(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

// Grey 8-bit images for the matcher; 16-bit mono keeps its top byte.
bool toMono8(const cv::Mat& image, cv::Mat* mono) {
  if (image.type() == CV_8UC1) {
    *mono = image;
  } else if (image.type() == CV_16UC1) {
    image.convertTo(*mono, CV_8U, 1.0 / 256.0);
  } else {
    return false;
  }
  return !image.empty();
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
  range_ = configuredDc1394ExposureRange(options_, framePeriod());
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
  return 1.0 / options_.frame_rate;
}

void Dc1394StereoCamera::commandExposure(const Exposure& exposure) {
  wanted_ = exposure;
  if (!isOpen()) return;  // applied when the camera opens
  std::string error;
  if (!applyCommand(&error)) command_error_ = error;
}

bool Dc1394StereoCamera::setCameraAutoExposure(std::string* error) {
  camera_auto_ = true;
  for (const auto& camera : cameras_) {
    std::string failure;
    if (!setDc1394AutoExposure(*camera.device, &failure)) {
      *error =
          describeDc1394Camera(*bus_, camera.device->guid(), camera.eye, camera.device->model()) +
          ": " + failure;
      return false;
    }
  }
  return true;
}

bool Dc1394StereoCamera::grab(StereoFrame* frame, std::string* error) {
  if (!isOpen()) {
    const double now = clock_();
    const std::string retrying = "; retrying every " + seconds(options_.retry_period_s);
    if (attempted_open_ && now - last_open_attempt_s_ < options_.retry_period_s) {
      // Not due yet: wait as a camera without a frame would, at most one period.
      sleep_(std::min(options_.retry_period_s - (now - last_open_attempt_s_), framePeriod()));
      *error = open_error_ + retrying;
      return false;
    }
    attempted_open_ = true;
    last_open_attempt_s_ = now;
    if (!tryOpen(&open_error_)) {
      *error = open_error_ + retrying;
      return false;
    }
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
  std::vector<Dc1394ExposureFeatures> features(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) {
    std::string failure;
    if (!setUpDc1394Exposure(*cameras[i].device, options_, framePeriod(), &features[i], &failure)) {
      *error = describeDc1394Camera(*bus_, cameras[i].device->guid(), cameras[i].eye,
                                    cameras[i].device->model()) +
               ": " + failure;
      cameras.clear();
      bus_->close();
      return false;
    }
  }
  cameras_ = std::move(cameras);
  features_ = std::move(features);
  range_ = dc1394ExposureRange(features_);
  absolute_ = std::all_of(features_.begin(), features_.end(),
                          [](const auto& f) { return f.shutter.absolute && f.gain.absolute; });
  consecutive_failures_ = 0;
  command_error_.clear();
  bool ok = true;
  if (camera_auto_) {
    ok = setCameraAutoExposure(error);
  } else if (wanted_) {
    ok = applyCommand(error);
  }
  if (!ok) {
    closeCameras();
    bus_->close();
  }
  return ok;
}

void Dc1394StereoCamera::closeCameras() {
  cameras_.clear();
  features_.clear();
}

bool Dc1394StereoCamera::applyCommand(std::string* error) {
  const Exposure clamped = clampExposure(*wanted_, range_);
  for (size_t i = 0; i < cameras_.size(); ++i) {
    Dc1394Device& device = *cameras_[i].device;
    std::string failure;
    Exposure applied;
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
    if (ok) ok = applyDc1394Exposure(device, features_[i], clamped, &applied, &failure);
    if (!ok) {
      *error = describeDc1394Camera(*bus_, device.guid(), cameras_[i].eye, device.model()) + ": " +
               failure;
      return false;
    }
    if (i == 0) applied_ = applied;
  }
  camera_auto_ = false;
  commands_.push_back({clock_(), applied_});
  return true;
}

std::optional<Exposure> Dc1394StereoCamera::exposureAt(double stamp_s) {
  if (camera_auto_) return std::nullopt;  // the camera decides, we do not know
  const double taken_by = stamp_s - options_.response_delay_s;
  // The last command at least the response delay old; older ones are done with.
  while (commands_.size() > 1 && commands_[1].time_s <= taken_by) commands_.pop_front();
  if (commands_.empty() || commands_.front().time_s > taken_by) return std::nullopt;
  return commands_.front().exposure;
}

bool Dc1394StereoCamera::captureFrame(StereoFrame* frame, std::string* error) {
  auto fail = [&](const std::string& what) {
    ++consecutive_failures_;
    *error = what + " (" + std::to_string(consecutive_failures_) + " of " +
             std::to_string(options_.max_consecutive_failures) + " consecutive failures)";
    if (consecutive_failures_ >= options_.max_consecutive_failures) {
      closeCameras();
      bus_->close();
      open_error_ = what;
      attempted_open_ = false;  // reopen at the next grab, then at the retry rate
      *error += "; closing the camera to reopen it";
    }
    return false;
  };
  if (!command_error_.empty()) {
    const std::string failure = command_error_;
    command_error_.clear();
    return fail(failure);
  }
  std::vector<Dc1394Image> images(cameras_.size());
  for (size_t i = 0; i < cameras_.size(); ++i) {
    Dc1394Device& device = *cameras_[i].device;
    const Dc1394Result result = device.capture(options_.interleaved, &images[i]);
    if (!result.ok()) {
      return fail(describeDc1394Camera(*bus_, device.guid(), cameras_[i].eye, device.model()) +
                  ": " + result.call + " failed: " + result.text);
    }
  }
  cv::Mat left, right;
  if (options_.interleaved) {
    const cv::Mat& stacked = images[0].image;
    if (stacked.type() != CV_8UC1 || stacked.rows < 2 || stacked.rows % 2 != 0) {
      return fail(describeDc1394Camera(*bus_, cameras_[0].device->guid(), cameras_[0].eye) +
                  ": deinterlaced frame " + sizeOf(stacked) +
                  " is not 8-bit with the two eyes stacked");
    }
    const int rows = stacked.rows / 2;
    const cv::Mat first = stacked.rowRange(0, rows).clone();
    const cv::Mat second = stacked.rowRange(rows, stacked.rows).clone();
    left = options_.interleaved_first_is_left ? first : second;
    right = options_.interleaved_first_is_left ? second : first;
  } else {
    if (!toMono8(images[0].image, &left) || !toMono8(images[1].image, &right)) {
      return fail("frames from " + formatDc1394Guid(cameras_[0].device->guid()) + " (left) and " +
                  formatDc1394Guid(cameras_[1].device->guid()) +
                  " (right) are not 8- or 16-bit grey images");
    }
    if (left.size() != right.size()) {
      return fail("left frame " + sizeOf(left) + " from " +
                  formatDc1394Guid(cameras_[0].device->guid()) + " and right frame " +
                  sizeOf(right) + " from " + formatDc1394Guid(cameras_[1].device->guid()) +
                  " differ in size: set both to the same video mode and ROI");
    }
  }
  consecutive_failures_ = 0;
  width_ = left.cols;
  height_ = left.rows;
  frame->left = left;
  frame->right = right;
  frame->stamp_s = images[0].stamp_s;
  frame->sequence = sequence_++;
  frame->true_exposure = exposureAt(frame->stamp_s);
  frame->world_from_camera.reset();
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
