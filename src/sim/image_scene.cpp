#include "hdr_stereo/sim/image_scene.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hdr_stereo/sim/scene_file.h"

namespace hdr_stereo::sim {

namespace {

cv::Mat readImage(const std::string& path, int flags) {
  cv::Mat image = cv::imread(path, flags);
  if (image.empty()) throw SceneError(path + ": cannot read image");
  return image;
}

// sRGB grey in [0, 1] to linear reflectance: the data set's single exposure
// taken as albedo under flat light.
cv::Mat1f linearise(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat1f albedo;
  grey.convertTo(albedo, CV_32F, 1.0 / 255.0);
  for (auto& c : albedo) {
    c = c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
    c = std::max(c, 0.005f);  // no perfectly black surface
  }
  return albedo;
}

// Disparity [px] with unknown pixels (0) filled from the farther valid
// neighbour along the row (occlusions are background), for the geometry only.
cv::Mat1f filledDisparity(const cv::Mat1f& disparity) {
  cv::Mat1f filled = disparity.clone();
  for (int v = 0; v < filled.rows; ++v) {
    float* row = filled.ptr<float>(v);
    std::vector<float> left(filled.cols, 0.0f), right(filled.cols, 0.0f);
    float last = 0.0f;
    for (int u = 0; u < filled.cols; ++u) left[u] = last = row[u] > 0.0f ? row[u] : last;
    last = 0.0f;
    for (int u = filled.cols - 1; u >= 0; --u) right[u] = last = row[u] > 0.0f ? row[u] : last;
    for (int u = 0; u < filled.cols; ++u) {
      if (row[u] > 0.0f) continue;
      const float a = left[u], b = right[u];
      row[u] = (a > 0.0f && b > 0.0f) ? std::min(a, b) : std::max(a, b);
    }
  }
  return filled;
}

// 3-D points of one view in the left optical frame, and their normals.
void pointsAndNormals(const cv::Mat1f& disparity, const ImageSceneOptions& o,
                      const StereoCameraModel& model, double eye_x, double cx, cv::Mat3f* points,
                      cv::Mat3f* normals) {
  const cv::Mat1f filled = filledDisparity(disparity);
  cv::Mat1f depth(filled.size());
  for (int i = 0; i < static_cast<int>(filled.total()); ++i) {
    depth(i) = static_cast<float>(o.focal_px * o.baseline_m /
                                  std::max(1.0, filled(i) + o.disparity_offset_px));
  }
  cv::GaussianBlur(depth, depth, cv::Size(21, 21), 4.0);  // normals from a smooth surface
  points->create(depth.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth(v, u);
      (*points)(v, u) = cv::Vec3f(static_cast<float>((u - cx) * z / model.fx + eye_x),
                                  static_cast<float>((v - model.cy) * z / model.fy), z);
    }
  }
  normals->create(depth.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const cv::Vec3f du =
          (*points)(v, std::min(u + 1, depth.cols - 1)) - (*points)(v, std::max(u - 1, 0));
      const cv::Vec3f dv =
          (*points)(std::min(v + 1, depth.rows - 1), u) - (*points)(std::max(v - 1, 0), u);
      cv::Vec3f n = dv.cross(du);  // towards the camera (-z)
      const float norm = static_cast<float>(cv::norm(n));
      (*normals)(v, u) = norm > 0.0f ? n / norm : cv::Vec3f(0, 0, -1);
    }
  }
}

struct Field {
  Eigen::Vector3d lamp, centre, shadow_normal;
  double intensity_cd, ambient_lux, offset, softness;
};

void relight(const cv::Mat1f& albedo, const cv::Mat3f& points, const cv::Mat3f& normals,
             const Field& field, cv::Mat1f* luminance, cv::Mat1f* illuminance, cv::Mat1f* lit) {
  luminance->create(albedo.size());
  illuminance->create(albedo.size());
  lit->create(albedo.size());
  for (int i = 0; i < static_cast<int>(albedo.total()); ++i) {
    const cv::Vec3f& p = points(i);
    const Eigen::Vector3d point(p[0], p[1], p[2]);
    const cv::Vec3f& nv = normals(i);
    const Eigen::Vector3d normal(nv[0], nv[1], nv[2]);
    const Eigen::Vector3d to_lamp = field.lamp - point;
    const double r = to_lamp.norm();
    const double cosine = std::max(0.0, normal.dot(to_lamp) / r);
    const double side = field.shadow_normal.dot(point - field.centre) - field.offset;
    const double in_light = 0.5 - 0.5 * std::tanh(side / field.softness);
    const double lamp_lux = field.intensity_cd * cosine / (r * r) * in_light;
    (*lit)(i) = static_cast<float>(in_light);
    (*illuminance)(i) = static_cast<float>(lamp_lux + field.ambient_lux);
    (*luminance)(i) = static_cast<float>(albedo(i) * (lamp_lux + field.ambient_lux) / M_PI);
  }
}

}  // namespace

ImageScene ImageScene::load(const std::string& folder, const ImageSceneOptions& options) {
  const cv::Mat view1 = readImage(folder + "/view1.png", cv::IMREAD_COLOR);
  const cv::Mat view5 = readImage(folder + "/view5.png", cv::IMREAD_COLOR);
  const cv::Mat disp1 = readImage(folder + "/disp1.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat disp5 = readImage(folder + "/disp5.png", cv::IMREAD_GRAYSCALE);
  if (view5.size() != view1.size() || disp1.size() != view1.size() ||
      disp5.size() != view1.size()) {
    throw SceneError(folder + ": view1, view5, disp1 and disp5 must have the same size");
  }
  ImageScene scene;
  scene.model_.width = view1.cols;
  scene.model_.height = view1.rows;
  scene.model_.fx = scene.model_.fy = options.focal_px;
  scene.model_.cx = (view1.cols - 1) / 2.0;
  scene.model_.cy = (view1.rows - 1) / 2.0;
  scene.model_.baseline_m = options.baseline_m;
  disp1.convertTo(scene.left_disparity_, CV_32F, 1.0 / options.disparity_scale);
  disp5.convertTo(scene.right_disparity_, CV_32F, 1.0 / options.disparity_scale);

  cv::Mat3f left_points, left_normals, right_points, right_normals;
  // The data's disparity is offset: the right eye's principal point lies
  // disparity_offset_px further right, so that d + offset is the true disparity.
  pointsAndNormals(scene.left_disparity_, options, scene.model_, 0.0, scene.model_.cx, &left_points,
                   &left_normals);
  pointsAndNormals(scene.right_disparity_, options, scene.model_, options.baseline_m,
                   scene.model_.cx + options.disparity_offset_px, &right_points, &right_normals);

  // Where both views see a point, the right one takes the left one's normal:
  // normals from each view's quantised disparity differ, the surface does not.
  for (int v = 0; v < right_normals.rows; ++v) {
    for (int ur = 0; ur < right_normals.cols; ++ur) {
      const float d = scene.right_disparity_(v, ur);
      const int u = static_cast<int>(std::lround(ur + d));
      if (d <= 0.0f || u >= right_normals.cols) continue;
      if (std::abs(scene.left_disparity_(v, u) - d) > 1.0f) continue;
      right_normals(v, ur) = left_normals(v, u);
    }
  }

  // The field is placed relative to the scene: its median point and depth.
  std::vector<float> zs;
  for (const auto& p : left_points) zs.push_back(p[2]);
  std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
  const double median_z = zs[zs.size() / 2];
  Field field;
  field.centre = Eigen::Vector3d(0.0, 0.0, median_z);
  field.lamp = field.centre + options.lamp_offset * median_z;
  field.shadow_normal = options.shadow_normal.normalized();
  field.offset = options.shadow_offset_m;
  field.softness = std::max(1e-4, options.shadow_softness_m);
  field.ambient_lux = options.ambient_lux;
  // Lamp-lit illuminance facing the lamp at the median point = contrast x ambient.
  const double r = (field.lamp - field.centre).norm();
  field.intensity_cd = options.contrast_ratio * options.ambient_lux * r * r;

  relight(linearise(view1), left_points, left_normals, field, &scene.left_luminance_,
          &scene.left_illuminance_, &scene.left_lit_);
  cv::Mat1f right_lit;
  relight(linearise(view5), right_points, right_normals, field, &scene.right_luminance_,
          &scene.right_illuminance_, &right_lit);
  return scene;
}

void ImageScene::expose(const SensorModel& sensor, double shutter_s, double gain_db, uint64_t frame,
                        cv::Mat1b* left, cv::Mat1b* right) const {
  sensor.expose(left_luminance_, shutter_s, gain_db, 2 * frame, left);
  sensor.expose(right_luminance_, shutter_s, gain_db, 2 * frame + 1, right);
}

}  // namespace hdr_stereo::sim
