#include "hdr_stereo/camera/sim_stereo_camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo {
namespace camera {

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
}  // namespace

SimStereoCamera::SimStereoCamera(const std::string& scene_path,
                                 const SimStereoCameraOptions& options)
    : sensor_(options.sensor, options.seed) {
  require(options.width >= 16 && options.width <= 4096, "width must be in [16, 4096] pixels");
  require(options.height >= 16 && options.height <= 4096, "height must be in [16, 4096] pixels");
  require(options.response_delay_s >= 0.0 && options.response_delay_s <= 10.0,
          "response_delay_s must be in [0, 10] s");
  require(options.frame_rate_hz == 0.0 ||
              (options.frame_rate_hz >= 0.1 && options.frame_rate_hz <= 1000.0),
          "frame_rate_hz must be 0 (the scene's) or in [0.1, 1000] Hz");
  renderer_ = std::make_unique<sim::SceneRenderer>(sim::loadSceneFile(scene_path));
  for (const auto& [lamp, schedule] : options.lamp_schedules) {
    require(renderer_->setLampSchedule(lamp, schedule),
            "lamp_schedules names lamp '" + lamp + "', which " + scene_path + " does not have");
  }
  model_ = StereoCameraModel::reference(options.width, options.height);
  period_s_ = 1.0 / (options.frame_rate_hz > 0.0 ? options.frame_rate_hz
                                                 : renderer_->scene().frame_rate_hz);
  delay_s_ = options.response_delay_s;
  range_ = options.exposure_range;
  if (range_.shutter_max_s <= 0.0) range_.shutter_max_s = period_s_;
  require(range_.shutter_min_s > 0.0 && range_.shutter_min_s <= range_.shutter_max_s,
          "exposure_range shutter must satisfy 0 < shutter_min_s <= shutter_max_s");
  require(range_.gain_min_db <= range_.gain_max_db,
          "exposure_range gain must satisfy gain_min_db <= gain_max_db");
  current_ = clamp(options.initial_exposure);
}

std::unique_ptr<SimStereoCamera> SimStereoCamera::create(const std::string& scene_path,
                                                         const SimStereoCameraOptions& options,
                                                         std::string* error) {
  try {
    return std::make_unique<SimStereoCamera>(scene_path, options);
  } catch (const std::exception& e) {
    if (error) *error = e.what();
    return nullptr;
  }
}

Exposure SimStereoCamera::clamp(const Exposure& exposure) const {
  Exposure clamped;
  const double shutter =
      std::isfinite(exposure.shutter_s) ? exposure.shutter_s : range_.shutter_min_s;
  const double gain = std::isfinite(exposure.gain_db) ? exposure.gain_db : range_.gain_min_db;
  clamped.shutter_s = std::clamp(shutter, range_.shutter_min_s, range_.shutter_max_s);
  clamped.gain_db = std::clamp(gain, range_.gain_min_db, range_.gain_max_db);
  return clamped;
}

void SimStereoCamera::commandExposure(const Exposure& exposure) {
  // Issued at the time of the last grabbed frame (0 before the first).
  const double issued_s = next_sequence_ > 0 ? (next_sequence_ - 1) * period_s_ : 0.0;
  const double ready = std::ceil((issued_s + delay_s_) / period_s_ - 1e-9);
  const uint64_t sequence = std::max<uint64_t>(next_sequence_, static_cast<uint64_t>(ready));
  // A later command never takes effect before an earlier one.
  while (!pending_.empty() && pending_.back().sequence > sequence) pending_.pop_back();
  pending_.push_back({sequence, clamp(exposure)});
}

bool SimStereoCamera::setLampSchedule(const std::string& lamp,
                                      const std::vector<sim::LampInterval>& schedule) {
  return renderer_->setLampSchedule(lamp, schedule);
}

void SimStereoCamera::skipFrames(uint64_t frames) {
  next_sequence_ += frames;
  while (!pending_.empty() && pending_.front().sequence < next_sequence_) {
    current_ = pending_.front().exposure;
    pending_.pop_front();
  }
}

bool SimStereoCamera::grab(StereoFrame* frame, std::string* error) {
  if (!frame) {
    if (error) *error = "grab needs a frame to fill";
    return false;
  }
  const uint64_t sequence = next_sequence_++;
  while (!pending_.empty() && pending_.front().sequence <= sequence) {
    current_ = pending_.front().exposure;
    pending_.pop_front();
  }
  const double time_s = sequence * period_s_;
  renderer_->setTime(time_s);
  const Eigen::Isometry3d left_pose = renderer_->scene().trajectory.worldFromCamera(time_s);
  const Eigen::Isometry3d right_pose =
      left_pose * Eigen::Translation3d(model_.baseline_m, 0.0, 0.0);

  // Fresh buffers: a consumer may still hold the last frame's images.
  cv::Mat1f depth, left_luminance, right_luminance;
  renderer_->render(left_pose, model_, &left_luminance, &depth);
  renderer_->render(right_pose, model_, &right_luminance);
  cv::Mat1b left, right;
  sensor_.expose(left_luminance, current_.shutter_s, current_.gain_db, 2 * sequence, &left);
  sensor_.expose(right_luminance, current_.shutter_s, current_.gain_db, 2 * sequence + 1, &right);

  cv::Mat1f disparity(depth.size());
  const float fb = static_cast<float>(model_.fx * model_.baseline_m);
  for (int i = 0; i < static_cast<int>(depth.total()); ++i) {
    disparity(i) = std::isfinite(depth(i)) ? fb / depth(i) : 0.0f;
  }
  depth_ = depth;
  disparity_ = disparity;
  left_luminance_ = left_luminance;
  right_luminance_ = right_luminance;

  frame->left = left;
  frame->right = right;
  frame->stamp_s = time_s;
  frame->sequence = sequence;
  frame->true_exposure = current_;
  frame->world_from_camera = left_pose;
  return true;
}

}  // namespace camera
}  // namespace hdr_stereo
