#pragma once

// An image-based scene: a real rectified pair with ground-truth disparity for
// both views (Middlebury layout: view1.png, view5.png, disp1.png, disp5.png,
// disparity = value / scale, 0 unknown) is linearised, relit by an
// illumination field defined in 3-D (a lamp with inverse-square falloff and a
// shadow edge, lamp-lit : shadowed illuminance = contrast ratio) and exposed
// through the sensor model, so that brackets of real texture and geometry can
// be made. Both views are relit from the same 3-D field, so they stay
// consistent as a stereo pair.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>

#include "hdr_stereo/common/stereo_camera_model.h"
#include "hdr_stereo/sim/sensor_model.h"

namespace hdr_stereo::sim {

struct ImageSceneOptions {
  // Geometry of the pair (Middlebury 2005/2006 third size): z = f B / (d + offset).
  double focal_px = 3740.0 / 3.0;
  double baseline_m = 0.16;
  double disparity_offset_px = 80.0;
  double disparity_scale = 3.0;  // stored value per pixel of disparity
  // Illumination, in the left view's optical frame (x right, y down, z forward) [m].
  // Lamp position relative to the scene's median point, in units of its median depth.
  Eigen::Vector3d lamp_offset = Eigen::Vector3d(-0.6, -0.5, -0.4);
  // Shadow: points with normal . (p - median point) > shadow_offset_m are in
  // the lamp's shadow, with an edge blurred over shadow_softness_m.
  Eigen::Vector3d shadow_normal = Eigen::Vector3d(1.0, 0.25, 0.0);
  double shadow_offset_m = 0.0;
  double shadow_softness_m = 0.01;
  double contrast_ratio = 1000.0;  // lamp-lit : shadowed illuminance at the median point
  // Illuminance in the shadow: puts the relit range (~1e5:1 with the data's
  // albedos) inside what the sensor's exposure range can capture.
  double ambient_lux = 150.0;
};

class ImageScene {
 public:
  // Throws SceneError naming the file when an image is missing or sizes differ.
  static ImageScene load(const std::string& folder, const ImageSceneOptions& options = {});

  // Rectified model of the pair (the images' size, principal point at the
  // centre). The data's disparities are offset by disparity_offset_px from
  // true ones, so depth is f B / (d + offset), not model().depthFromDisparity(d).
  const StereoCameraModel& model() const { return model_; }
  // Luminance [cd/m^2] of the relit views.
  const cv::Mat1f& leftLuminance() const { return left_luminance_; }
  const cv::Mat1f& rightLuminance() const { return right_luminance_; }
  // Ground-truth disparity [px], 0 where unknown (as in the data set).
  const cv::Mat1f& leftDisparity() const { return left_disparity_; }
  const cv::Mat1f& rightDisparity() const { return right_disparity_; }
  // Illuminance [lux] the field gives each view's surface point.
  const cv::Mat1f& leftIlluminance() const { return left_illuminance_; }
  const cv::Mat1f& rightIlluminance() const { return right_illuminance_; }
  // Lamp-lit fraction (0 in shadow, 1 lit) of the left view.
  const cv::Mat1f& leftLit() const { return left_lit_; }

  // Both views through the sensor; `frame` selects the noise.
  void expose(const SensorModel& sensor, double shutter_s, double gain_db, uint64_t frame,
              cv::Mat1b* left, cv::Mat1b* right) const;

 private:
  StereoCameraModel model_;
  cv::Mat1f left_luminance_, right_luminance_, left_disparity_, right_disparity_, left_lit_;
  cv::Mat1f left_illuminance_, right_illuminance_;
};

}  // namespace hdr_stereo::sim
