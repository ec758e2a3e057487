#include "hdr_stereo/camera/sim_stereo_camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hdr_stereo/sim/scene_file.h"

#include <Eigen/Geometry>

namespace hdr_stereo::camera {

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
  require(options.glare.validate().empty(), options.glare.validate());
  require(options.motion_blur_step_px >= 0.0 && options.motion_blur_step_px <= 100.0,
          "motion_blur_step_px must be in [0, 100] pixels (0: no motion blur)");
  require(options.motion_blur_max_sub_poses >= 1 && options.motion_blur_max_sub_poses <= 64,
          "motion_blur_max_sub_poses must be in [1, 64]");
  require(options.right_gain_ratio >= 0.5 && options.right_gain_ratio <= 2.0,
          "right_gain_ratio must be in [0.5, 2]");
  require(options.right_rotation_deg.cwiseAbs().maxCoeff() <= 5.0,
          "right_rotation_deg must be within [-5, 5] degrees about each axis");
  require(options.pose_noise.validate().empty(), options.pose_noise.validate());
  require(options.gain_lag_frames >= -3 && options.gain_lag_frames <= 3,
          "gain_lag_frames must be in [-3, 3] frames");
  require(options.command_jitter_probability >= 0.0 && options.command_jitter_probability <= 1.0,
          "command_jitter_probability must be in [0, 1]");
  require(options.eye_lag_probability >= 0.0 && options.eye_lag_probability <= 1.0,
          "eye_lag_probability must be in [0, 1]");
  options_ = options;
  renderer_ =
      std::make_unique<sim::SceneRenderer>(sim::loadSceneFile(scene_path), options.rendering);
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
  current_[0] = current_[1] = clamp(options.initial_exposure);
  const cv::Size size(model_.width, model_.height);
  left_pattern_ = sensor_.makeFixedPattern(size, 0, 1.0);
  right_pattern_ = sensor_.makeFixedPattern(size, 1, options.right_gain_ratio);
  if (options.pose_noise.enabled()) {
    pose_noise_ = std::make_unique<sim::OdometryNoise>(options.pose_noise, options.seed);
  }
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

double SimStereoCamera::transitionDraw() {
  // SplitMix64 of (seed, draw): reproducible per seed, independent of the
  // noise table and of how many frames were rendered.
  uint64_t z =
      options_.seed * 0x9E3779B97F4A7C15ull + (++transition_draws_) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

void SimStereoCamera::commandExposure(const Exposure& exposure) {
  // Issued at the time of the last grabbed frame (0 before the first).
  const double issued_s = next_sequence_ > 0 ? (next_sequence_ - 1) * period_s_ : 0.0;
  const double ready = std::ceil((issued_s + delay_s_) / period_s_ - 1e-9);
  uint64_t sequence = std::max<uint64_t>(next_sequence_, static_cast<uint64_t>(ready));
  // Drawn only where the effect is on, so that without it the frames are
  // those of the camera before it.
  if (options_.command_jitter_probability > 0.0 &&
      transitionDraw() < options_.command_jitter_probability) {
    ++sequence;
  }
  const bool right_late =
      options_.eye_lag_probability > 0.0 && transitionDraw() < options_.eye_lag_probability;
  const Exposure clamped = clamp(exposure);
  for (int eye = 0; eye < 2; ++eye) {
    const uint64_t shutter_at = sequence + (eye == 1 && right_late ? 1 : 0);
    const int64_t gain_at = static_cast<int64_t>(shutter_at) + options_.gain_lag_frames;
    const uint64_t at[2] = {shutter_at, static_cast<uint64_t>(std::max<int64_t>(
                                            static_cast<int64_t>(next_sequence_), gain_at))};
    const double value[2] = {clamped.shutter_s, clamped.gain_db};
    for (int feature = 0; feature < 2; ++feature) {
      // A later command never takes effect before an earlier one.
      auto& pending = pending_[eye][feature];
      while (!pending.empty() && pending.back().sequence > at[feature]) pending.pop_back();
      pending.push_back({at[feature], value[feature]});
    }
  }
}

void SimStereoCamera::applyPending(uint64_t sequence) {
  for (int eye = 0; eye < 2; ++eye) {
    for (int feature = 0; feature < 2; ++feature) {
      auto& pending = pending_[eye][feature];
      while (!pending.empty() && pending.front().sequence <= sequence) {
        (feature == 0 ? current_[eye].shutter_s : current_[eye].gain_db) = pending.front().value;
        pending.pop_front();
      }
    }
  }
}

bool SimStereoCamera::setLampSchedule(const std::string& lamp,
                                      const std::vector<sim::LampInterval>& schedule) {
  return renderer_->setLampSchedule(lamp, schedule);
}

void SimStereoCamera::skipFrames(uint64_t frames) {
  next_sequence_ += frames;
  if (next_sequence_ > 0) applyPending(next_sequence_ - 1);
}

Eigen::Isometry3d SimStereoCamera::rightFromLeft() const {
  Eigen::Isometry3d right(Eigen::Translation3d(model_.baseline_m, 0.0, 0.0));
  const Eigen::Vector3d r = options_.right_rotation_deg * (M_PI / 180.0);
  if (!r.isZero()) {
    right.linear() = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  }
  return right;
}

int SimStereoCamera::subPoses(double time_s, double shutter_s, const Eigen::Isometry3d& left_pose,
                              const cv::Mat1f& depth) const {
  const sim::Trajectory& trajectory = renderer_->scene().trajectory;
  const Eigen::Isometry3d start = trajectory.worldFromCamera(time_s - shutter_s / 2);
  const Eigen::Isometry3d end = trajectory.worldFromCamera(time_s + shutter_s / 2);
  // Image motion over the shutter: of the sky (rotation only) and of the
  // surfaces seen at a grid of pixels (their ground-truth depth).
  double motion_px =
      model_.fx * Eigen::AngleAxisd(start.linear().transpose() * end.linear()).angle();
  const Eigen::Isometry3d start_from_world = start.inverse(), end_from_world = end.inverse();
  constexpr int kGrid = 16;
  for (int gy = 0; gy < kGrid; ++gy) {
    for (int gx = 0; gx < kGrid; ++gx) {
      const int u = (2 * gx + 1) * model_.width / (2 * kGrid);
      const int v = (2 * gy + 1) * model_.height / (2 * kGrid);
      const float z = depth(v, u);
      if (!std::isfinite(z)) continue;
      const Eigen::Vector3d point = left_pose * Eigen::Vector3d(z * (u - model_.cx) / model_.fx,
                                                                z * (v - model_.cy) / model_.fy, z);
      const Eigen::Vector3d a = start_from_world * point, b = end_from_world * point;
      if (a.z() < model_.fx * 1e-4 || b.z() < model_.fx * 1e-4) continue;
      motion_px = std::max(motion_px, std::hypot(model_.fx * (a.x() / a.z() - b.x() / b.z()),
                                                 model_.fy * (a.y() / a.z() - b.y() / b.z())));
    }
  }
  const int n = static_cast<int>(std::ceil(motion_px / options_.motion_blur_step_px - 1e-9));
  return std::clamp(n, 1, options_.motion_blur_max_sub_poses);
}

void SimStereoCamera::renderBlurred(double time_s, double shutter_s, int sub_poses, bool right,
                                    const cv::Mat1f* centre, cv::Mat1f* luminance) {
  const sim::Trajectory& trajectory = renderer_->scene().trajectory;
  const Eigen::Isometry3d right_from_left = rightFromLeft();
  std::vector<Eigen::Isometry3d> poses(sub_poses);
  std::vector<const cv::Mat1f*> rendered(sub_poses, nullptr);
  for (int k = 0; k < sub_poses; ++k) {
    if (centre && sub_poses % 2 == 1 && k == sub_poses / 2) {
      rendered[k] = centre;  // the mid-shutter pose: already rendered
      continue;
    }
    const double t = time_s + shutter_s * ((k + 0.5) / sub_poses - 0.5);
    poses[k] = trajectory.worldFromCamera(t);
    if (right) poses[k] = poses[k] * right_from_left;
  }
  cv::Mat1f sum;
  renderer_->renderSum(poses, rendered, model_, &sum);
  *luminance = sum * (1.0 / sub_poses);
}

bool SimStereoCamera::grab(StereoFrame* frame, std::string* error) {
  if (!frame) {
    if (error) *error = "grab needs a frame to fill";
    return false;
  }
  const uint64_t sequence = next_sequence_++;
  applyPending(sequence);
  const Exposure& left_exposure = current_[0];
  const Exposure& right_exposure = current_[1];
  const double time_s = sequence * period_s_;
  renderer_->setTime(time_s);
  const Eigen::Isometry3d left_pose = renderer_->scene().trajectory.worldFromCamera(time_s);
  const Eigen::Isometry3d right_pose = left_pose * rightFromLeft();

  // Fresh buffers: a consumer may still hold the last frame's images.
  cv::Mat1f depth, left_luminance, right_luminance;
  // Lamp flicker over each eye's own shutter, centred on the frame time as
  // the motion blur's is; the eyes are exposed at the same time (the
  // simulator has no time offset between them).
  renderer_->setExposureInterval(time_s - left_exposure.shutter_s / 2, left_exposure.shutter_s);
  renderer_->render(left_pose, model_, &left_luminance, &depth);
  last_sub_poses_ =
      options_.motion_blur_step_px > 0.0
          ? subPoses(time_s, std::max(left_exposure.shutter_s, right_exposure.shutter_s), left_pose,
                     depth)
          : 1;
  if (last_sub_poses_ > 1) {
    cv::Mat1f centre = left_luminance;
    renderBlurred(time_s, left_exposure.shutter_s, last_sub_poses_, false, &centre,
                  &left_luminance);
    renderer_->setExposureInterval(time_s - right_exposure.shutter_s / 2, right_exposure.shutter_s);
    renderBlurred(time_s, right_exposure.shutter_s, last_sub_poses_, true, nullptr,
                  &right_luminance);
  } else {
    renderer_->setExposureInterval(time_s - right_exposure.shutter_s / 2, right_exposure.shutter_s);
    renderer_->render(right_pose, model_, &right_luminance);
  }
  sim::applyVeilingGlare(options_.glare, &left_luminance);
  sim::applyVeilingGlare(options_.glare, &right_luminance);
  cv::Mat1b left, right;
  sensor_.expose(left_luminance, left_exposure.shutter_s, left_exposure.gain_db, 2 * sequence,
                 &left, left_pattern_.gain.empty() ? nullptr : &left_pattern_);
  sensor_.expose(right_luminance, right_exposure.shutter_s, right_exposure.gain_db,
                 2 * sequence + 1, &right, right_pattern_.gain.empty() ? nullptr : &right_pattern_);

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
  // Each eye's applied exposure, as the dc1394 backend reports both cameras'.
  frame->true_exposure = left_exposure;
  frame->true_exposure_right = right_exposure;
  last_eye_exposures_ = {left_exposure, right_exposure};
  if (!options_.report_exposure) {
    frame->true_exposure.reset();
    frame->true_exposure_right.reset();
    frame->left_exposure_reported = frame->right_exposure_reported = false;
  }
  frame->eye_offset_s = 0.0;
  true_pose_ = left_pose;
  frame->world_from_camera = pose_noise_ ? pose_noise_->reported(left_pose) : left_pose;
  return true;
}

}  // namespace hdr_stereo::camera
