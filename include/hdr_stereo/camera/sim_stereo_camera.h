#pragma once

// The simulator backend of the camera interface: renders a scene file through
// the sensor model, with the reference camera's response delay to exposure
// commands, and gives the ground truth of each frame. Scene time advances by
// one frame period per grab, so it does not depend on machine speed.

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hdr_stereo/camera/stereo_camera.h"
#include "hdr_stereo/sim/lens_glare.h"
#include "hdr_stereo/sim/odometry_noise.h"
#include "hdr_stereo/sim/scene_renderer.h"
#include "hdr_stereo/sim/sensor_model.h"

namespace hdr_stereo::camera {

struct SimStereoCameraOptions {
  uint64_t seed = 1;  // same seed, same images
  int width = 640;    // [pixels]; the reference optics keep their field of view
  int height = 480;
  double response_delay_s = 0.2;  // command to first frame taken with it
  double frame_rate_hz = 0.0;     // 0: the scene file's frame rate
  // shutter_max_s = 0 means one frame period.
  ExposureRange exposure_range{20e-6, 0.0, 0.0, 12.0, 1, 4095, 0, 4095};
  Exposure initial_exposure{0.005, 0.0};
  sim::SensorParameters sensor;
  // Per lamp name, on/off intervals in scene time replacing the file's.
  std::map<std::string, std::vector<sim::LampInterval>> lamp_schedules;

  // Realism (doc/simulator.md, "Camera presets"); the defaults are the ideal
  // camera, sim_camera_preset.h sets them as a whole.
  sim::RendererOptions rendering;  // indirect light, weakly textured materials
  sim::GlareParameters glare;      // the lens's veiling glare
  // Motion blur: > 0 integrates the scene over the shutter (centred on the
  // frame time) at sub-poses at most this far apart in image motion [px];
  // 0: the pose at the frame time only.
  double motion_blur_step_px = 0.0;
  int motion_blur_max_sub_poses = 16;
  double right_gain_ratio = 1.0;  // the right eye's gain relative to the left's
  // Residual rotation of the right eye after rectification, about its optical
  // x (pitch), y (yaw) and z (roll) axes [deg].
  Eigen::Vector3d right_rotation_deg = Eigen::Vector3d::Zero();
  // Drift of the reported pose (frame.world_from_camera); rendering uses the true one.
  sim::OdometryNoiseParameters pose_noise;

  // Exposure transitions as real cameras have them (doc/simulator.md,
  // "Exposure transitions"); the defaults take every command on schedule, on
  // both eyes, shutter and gain together.
  // Frames between a command's SHUTTER and its GAIN taking effect (-1: gain a
  // frame before the shutter, as libcamera's default sensor delays; -3..3).
  int gain_lag_frames = 0;
  // Chance that a command takes effect one frame late on both eyes (where in
  // the frame the host wrote it, against where the sensor latches it), 0..1.
  double command_jitter_probability = 0.0;
  // Chance that the right eye takes a command one frame after the left (free
  // running eyes out of phase by up to half a period), 0..1.
  double eye_lag_probability = 0.0;
  // false: the frames say neither eye's exposure (true_exposure unset, as a
  // camera without read-back), for the rule that tells the eyes apart by
  // their levels; lastEyeExposures() keeps the truth.
  bool report_exposure = true;
};

class SimStereoCamera : public StereoCamera {
 public:
  // Throws sim::SceneError naming the file and line, or std::invalid_argument
  // for bad options (naming the option).
  SimStereoCamera(const std::string& scene_path, const SimStereoCameraOptions& options = {});
  // The same without exceptions: nullptr and `error` set on failure.
  static std::unique_ptr<SimStereoCamera> create(const std::string& scene_path,
                                                 const SimStereoCameraOptions& options,
                                                 std::string* error);

  StereoCameraModel model() const override { return model_; }
  ExposureRange exposureRange() const override { return range_; }
  double framePeriod() const override { return period_s_; }
  // Clamped to exposureRange(); first used by the frame at or after
  // (time of the last grabbed frame + response delay), and never the one already grabbed.
  void commandExposure(const Exposure& exposure) override;
  bool grab(StereoFrame* frame, std::string* error) override;
  // Advances the clock by `frames` periods without rendering (pending
  // commands that fall due are applied as if those frames were grabbed).
  void skipFrames(uint64_t frames);

  // Ground truth of the last grabbed frame, left view: z of the visible surface
  // [m] (+inf where none, e.g. sky) and disparity f*B/z [px] (0 where none). CV_32F.
  // Each eye's exposure at the last frame, whether or not the frames report it.
  const std::pair<Exposure, Exposure>& lastEyeExposures() const { return last_eye_exposures_; }
  const cv::Mat1f& groundTruthDepth() const { return depth_; }
  const cv::Mat1f& groundTruthDisparity() const { return disparity_; }
  // Luminance [cd/m^2] reaching the sensor in the last frame (after motion
  // blur and glare, before the sensor), left and right.
  const cv::Mat1f& leftLuminance() const { return left_luminance_; }
  const cv::Mat1f& rightLuminance() const { return right_luminance_; }
  double frameRate() const { return 1.0 / period_s_; }
  // Scene time of the next frame to be grabbed [s].
  double nextFrameTime() const { return next_sequence_ * period_s_; }
  uint64_t nextSequence() const { return next_sequence_; }
  // Exposure the next frame will be taken with, if no command changes it
  // (the left eye's; currentExposure(1) the right eye's).
  Exposure currentExposure(int eye = 0) const { return current_[eye]; }
  // Time of the trajectory's last waypoint [s] (0 for a static scene).
  double trajectoryDuration() const { return renderer_->scene().trajectory.duration(); }
  const sim::Scene& scene() const { return renderer_->scene(); }
  sim::SceneRenderer& renderer() { return *renderer_; }
  const sim::SensorModel& sensor() const { return sensor_; }
  // True pose of the left optical frame of the last frame (the frame's
  // world_from_camera carries the pose noise, when there is any).
  const Eigen::Isometry3d& trueWorldFromCamera() const { return true_pose_; }
  // Sub-poses the last frame's images integrate (1: no motion blur).
  int lastSubPoses() const { return last_sub_poses_; }
  // False when the scene has no lamp of that name.
  bool setLampSchedule(const std::string& lamp, const std::vector<sim::LampInterval>& schedule);

 private:
  Exposure clamp(const Exposure& exposure) const;
  // Sub-poses needed over [time - shutter / 2, time + shutter / 2].
  int subPoses(double time_s, double shutter_s, const Eigen::Isometry3d& left_pose,
               const cv::Mat1f& depth) const;
  Eigen::Isometry3d rightFromLeft() const;
  // Luminance of one eye, blurred over the shutter by `sub_poses` poses.
  void renderBlurred(double time_s, double shutter_s, int sub_poses, bool right,
                     const cv::Mat1f* centre, cv::Mat1f* luminance);

  std::unique_ptr<sim::SceneRenderer> renderer_;
  std::pair<Exposure, Exposure> last_eye_exposures_;  // left, right
  sim::SensorModel sensor_;
  StereoCameraModel model_;
  ExposureRange range_;
  double period_s_ = 0.04;
  double delay_s_ = 0.2;
  Exposure current_[2];  // per eye: left, right
  struct Pending {
    uint64_t sequence;  // first frame taken with it
    double value;       // shutter [s] or gain [dB]
  };
  // Per eye (left, right) and feature (shutter, gain): values not yet in force.
  std::deque<Pending> pending_[2][2];
  uint64_t transition_draws_ = 0;        // commands drawn for jitter and eye lag so far
  double transitionDraw();               // uniform in [0, 1), from the seed
  void applyPending(uint64_t sequence);  // what is due by frame `sequence`
  uint64_t next_sequence_ = 0;
  SimStereoCameraOptions options_;
  sim::FixedPattern left_pattern_, right_pattern_;
  std::unique_ptr<sim::OdometryNoise> pose_noise_;
  Eigen::Isometry3d true_pose_ = Eigen::Isometry3d::Identity();
  int last_sub_poses_ = 1;
  cv::Mat1f depth_, disparity_, left_luminance_, right_luminance_;
};

}  // namespace hdr_stereo::camera
