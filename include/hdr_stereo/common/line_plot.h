#pragma once

// Line plots as images (PNG through cv::imwrite), for the experiments whose
// result is a curve over time: no plotting library is needed on a robot.

#include <opencv2/core.hpp>

#include <string>
#include <utility>
#include <vector>

namespace hdr_stereo {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;      // same length as x; non-finite values break the line
  cv::Scalar color{0, 0, 0};  // BGR
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int width = 960;   // [pixels]
  int height = 480;  // [pixels]
  // x intervals drawn as a shaded band behind the curves (e.g. "lamp on").
  std::vector<std::pair<double, double>> shaded_x;
  std::string shaded_label;
};

// Axes span the data (y from 0 when all y >= 0). Throws std::invalid_argument
// when a series' x and y differ in length or there is no finite point at all.
cv::Mat renderLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace hdr_stereo
