#include "hdr_stereo/common/line_plot.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace hdr_stereo {

namespace {

constexpr int kLeftMargin = 80;
constexpr int kRightMargin = 180;  // room for the legend
constexpr int kTopMargin = 40;
constexpr int kBottomMargin = 50;
const cv::Scalar kAxisColor(60, 60, 60);
const cv::Scalar kGridColor(225, 225, 225);
const cv::Scalar kShadeColor(200, 240, 255);

std::string formatTick(double value) {
  char text[32];
  if (std::abs(value) >= 10000) {
    std::snprintf(text, sizeof(text), "%.0fk", value / 1000.0);
  } else if (std::abs(value) >= 10 || value == std::floor(value)) {
    std::snprintf(text, sizeof(text), "%.0f", value);
  } else {
    std::snprintf(text, sizeof(text), "%.2g", value);
  }
  return text;
}

// A "nice" tick step (1, 2 or 5 x 10^k) giving about `target` ticks over span.
double tickStep(double span, int target) {
  const double raw = span / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double factor : {1.0, 2.0, 5.0}) {
    if (factor * magnitude >= raw) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

}  // namespace

cv::Mat renderLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& options) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("plot series '" + s.label + "': x and y differ in length");
    }
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, s.y[i]);
      y_max = std::max(y_max, s.y[i]);
    }
  }
  if (!std::isfinite(x_min)) throw std::invalid_argument("plot has no finite point");
  if (y_min >= 0.0) y_min = 0.0;
  if (x_max <= x_min) x_max = x_min + 1.0;
  if (y_max <= y_min) y_max = y_min + 1.0;
  y_max += 0.05 * (y_max - y_min);

  cv::Mat image(options.height, options.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int plot_w = options.width - kLeftMargin - kRightMargin;
  const int plot_h = options.height - kTopMargin - kBottomMargin;
  auto px = [&](double x) {
    return kLeftMargin + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * plot_w));
  };
  auto py = [&](double y) {
    return kTopMargin + plot_h -
           static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * plot_h));
  };

  for (const auto& band : options.shaded_x) {
    cv::rectangle(image, cv::Point(px(std::max(band.first, x_min)), kTopMargin),
                  cv::Point(px(std::min(band.second, x_max)), kTopMargin + plot_h), kShadeColor,
                  cv::FILLED);
  }
  const double x_step = tickStep(x_max - x_min, 8), y_step = tickStep(y_max - y_min, 6);
  for (double x = std::ceil(x_min / x_step) * x_step; x <= x_max + 1e-9; x += x_step) {
    cv::line(image, cv::Point(px(x), kTopMargin), cv::Point(px(x), kTopMargin + plot_h),
             kGridColor);
    cv::putText(image, formatTick(x), cv::Point(px(x) - 10, kTopMargin + plot_h + 18),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kAxisColor, 1, cv::LINE_AA);
  }
  for (double y = std::ceil(y_min / y_step) * y_step; y <= y_max + 1e-9; y += y_step) {
    cv::line(image, cv::Point(kLeftMargin, py(y)), cv::Point(kLeftMargin + plot_w, py(y)),
             kGridColor);
    cv::putText(image, formatTick(y), cv::Point(8, py(y) + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                kAxisColor, 1, cv::LINE_AA);
  }
  cv::rectangle(image, cv::Point(kLeftMargin, kTopMargin),
                cv::Point(kLeftMargin + plot_w, kTopMargin + plot_h), kAxisColor);

  for (const auto& s : series) {
    for (size_t i = 1; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i - 1]) || !std::isfinite(s.y[i])) continue;
      cv::line(image, cv::Point(px(s.x[i - 1]), py(s.y[i - 1])), cv::Point(px(s.x[i]), py(s.y[i])),
               s.color, 2, cv::LINE_AA);
    }
  }

  int legend_y = kTopMargin + 15;
  const int legend_x = kLeftMargin + plot_w + 12;
  for (const auto& s : series) {
    cv::line(image, cv::Point(legend_x, legend_y - 4), cv::Point(legend_x + 24, legend_y - 4),
             s.color, 3);
    cv::putText(image, s.label, cv::Point(legend_x + 30, legend_y), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                kAxisColor, 1, cv::LINE_AA);
    legend_y += 20;
  }
  if (!options.shaded_x.empty() && !options.shaded_label.empty()) {
    cv::rectangle(image, cv::Point(legend_x, legend_y - 10), cv::Point(legend_x + 24, legend_y),
                  kShadeColor, cv::FILLED);
    cv::putText(image, options.shaded_label, cv::Point(legend_x + 30, legend_y),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kAxisColor, 1, cv::LINE_AA);
  }
  cv::putText(image, options.title, cv::Point(kLeftMargin, 18), cv::FONT_HERSHEY_SIMPLEX, 0.55,
              kAxisColor, 1, cv::LINE_AA);
  cv::putText(image, options.x_label, cv::Point(kLeftMargin + plot_w / 2 - 40, options.height - 12),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, kAxisColor, 1, cv::LINE_AA);
  cv::putText(image, options.y_label, cv::Point(8, kTopMargin - 5), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              kAxisColor, 1, cv::LINE_AA);
  return image;
}

}  // namespace hdr_stereo
