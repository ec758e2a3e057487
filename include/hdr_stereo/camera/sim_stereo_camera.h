#pragma once

// The simulator backend of the camera interface: renders a scene file through
// the sensor model, with the reference camera's response delay to exposure
// commands, and gives the ground truth of each frame. Scene time advances by
// one frame period per grab, so it does not depend on machine speed.

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hdr_stereo/camera/stereo_camera.h"
#include "hdr_stereo/sim/scene_renderer.h"
#include "hdr_stereo/sim/sensor_model.h"

namespace hdr_stereo {
namespace camera {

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
  const cv::Mat1f& groundTruthDepth() const { return depth_; }
  const cv::Mat1f& groundTruthDisparity() const { return disparity_; }
  // Scene luminance [cd/m^2] of the last frame (before the sensor), left and right.
  const cv::Mat1f& leftLuminance() const { return left_luminance_; }
  const cv::Mat1f& rightLuminance() const { return right_luminance_; }
  double frameRate() const { return 1.0 / period_s_; }
  // Scene time of the next frame to be grabbed [s].
  double nextFrameTime() const { return next_sequence_ * period_s_; }
  uint64_t nextSequence() const { return next_sequence_; }
  // Exposure the next frame will be taken with, if no command changes it.
  Exposure currentExposure() const { return current_; }
  // Time of the trajectory's last waypoint [s] (0 for a static scene).
  double trajectoryDuration() const { return renderer_->scene().trajectory.duration(); }
  const sim::Scene& scene() const { return renderer_->scene(); }
  sim::SceneRenderer& renderer() { return *renderer_; }
  const sim::SensorModel& sensor() const { return sensor_; }
  // False when the scene has no lamp of that name.
  bool setLampSchedule(const std::string& lamp, const std::vector<sim::LampInterval>& schedule);

 private:
  Exposure clamp(const Exposure& exposure) const;

  std::unique_ptr<sim::SceneRenderer> renderer_;
  sim::SensorModel sensor_;
  StereoCameraModel model_;
  ExposureRange range_;
  double period_s_ = 0.04;
  double delay_s_ = 0.2;
  Exposure current_;
  struct Pending {
    uint64_t sequence;  // first frame taken with it
    Exposure exposure;
  };
  std::deque<Pending> pending_;
  uint64_t next_sequence_ = 0;
  cv::Mat1f depth_, disparity_, left_luminance_, right_luminance_;
};

}  // namespace camera
}  // namespace hdr_stereo
