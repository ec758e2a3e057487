#include "hdr_stereo/mapping/top_view.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>

#include "hdr_stereo/mapping/occupied_voxels.h"

namespace hdr_stereo::mapping {

namespace {
const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kPathColour(0, 0, 0);
const cv::Scalar kTextColour(40, 40, 40);
const cv::Scalar kOffTruthColour(150, 150, 150);
const cv::Scalar kTruthOutlineColour(0, 0, 0);
}  // namespace

namespace {

// The occupied cells drawn: those in the height band, lower ones first
// (painter's order: what is seen from above wins).
std::vector<OccupiedCell> drawnCells(const octomap::OcTree& tree, const TopViewOptions& options) {
  auto cells = occupiedCells(tree);
  cells.erase(std::remove_if(cells.begin(), cells.end(),
                             [&](const OccupiedCell& cell) {
                               return !(cell.centre.z() >= options.min_z &&
                                        cell.centre.z() <= options.max_z);
                             }),
              cells.end());
  std::sort(cells.begin(), cells.end(), [](const OccupiedCell& a, const OccupiedCell& b) {
    return a.centre.z() < b.centre.z();
  });
  return cells;
}

TopViewExtent extentOf(const std::vector<OccupiedCell>& cells, const TopViewOptions& options) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min, z_min = x_min, z_max = -x_min;
  auto extend = [&](const Eigen::Vector3d& p, double half) {
    x_min = std::min(x_min, p.x() - half);
    x_max = std::max(x_max, p.x() + half);
    y_min = std::min(y_min, p.y() - half);
    y_max = std::max(y_max, p.y() + half);
  };
  for (const auto& cell : cells) {
    extend(cell.centre, cell.size / 2);
    z_min = std::min(z_min, cell.centre.z());
    z_max = std::max(z_max, cell.centre.z());
  }
  for (const auto& p : options.path) extend(p, 0.0);
  TopViewExtent extent;
  if (std::isfinite(x_min)) {
    extent.x_min = x_min - options.margin_m, extent.x_max = x_max + options.margin_m;
    extent.y_min = y_min - options.margin_m, extent.y_max = y_max + options.margin_m;
  } else {
    extent.x_min = extent.y_min = -options.margin_m;
    extent.x_max = extent.y_max = 1.0 + options.margin_m;
  }
  if (std::isfinite(z_min)) extent.z_min = z_min, extent.z_max = z_max;
  return extent;
}

using CellIndex = std::array<long, 3>;

CellIndex indexOf(const Eigen::Vector3d& p, double resolution) {
  return {static_cast<long>(std::floor(p.x() / resolution)),
          static_cast<long>(std::floor(p.y() / resolution)),
          static_cast<long>(std::floor(p.z() / resolution))};
}

// Whether a true voxel lies within `tolerance` voxels of `p` along every axis.
bool nearTruth(const std::set<CellIndex>& truth, const Eigen::Vector3d& p, double resolution,
               int tolerance) {
  const CellIndex c = indexOf(p, resolution);
  for (long dx = -tolerance; dx <= tolerance; ++dx) {
    for (long dy = -tolerance; dy <= tolerance; ++dy) {
      for (long dz = -tolerance; dz <= tolerance; ++dz) {
        if (truth.count({c[0] + dx, c[1] + dy, c[2] + dz})) return true;
      }
    }
  }
  return false;
}

}  // namespace

TopViewExtent topViewExtent(const octomap::OcTree& tree, const TopViewOptions& options) {
  return extentOf(drawnCells(tree, options), options);
}

TopViewExtent unite(const TopViewExtent& a, const TopViewExtent& b) {
  return {std::min(a.x_min, b.x_min), std::max(a.x_max, b.x_max), std::min(a.y_min, b.y_min),
          std::max(a.y_max, b.y_max), std::min(a.z_min, b.z_min), std::max(a.z_max, b.z_max)};
}

cv::Mat renderTopView(const octomap::OcTree& tree, const TopViewOptions& options) {
  const auto cells = drawnCells(tree, options);
  const TopViewExtent extent = options.extent ? *options.extent : extentOf(cells, options);
  const double x_min = extent.x_min, x_max = extent.x_max;
  const double y_min = extent.y_min, y_max = extent.y_max;
  const double z_min = extent.z_min, z_max = extent.z_max;

  const double scale = options.pixels_per_m;
  const int width = std::max(1, static_cast<int>(std::ceil((x_max - x_min) * scale)));
  const int height = std::max(1, static_cast<int>(std::ceil((y_max - y_min) * scale)));
  cv::Mat image(height, width, CV_8UC3, kBackground);
  auto pixel = [&](double x, double y) {
    return cv::Point2d((x - x_min) * scale, (y_max - y) * scale);
  };

  const double resolution = tree.getResolution();
  std::set<CellIndex> truth;
  for (const auto& p : options.truth) truth.insert(indexOf(p, resolution));
  const bool with_truth = !truth.empty();
  for (const auto& cell : cells) {
    const Eigen::Vector3f rgb = heightColour(cell.centre.z(), z_min, z_max);
    const bool off =
        with_truth && !nearTruth(truth, cell.centre, resolution, options.truth_tolerance_voxels);
    const cv::Scalar bgr =
        off ? kOffTruthColour : cv::Scalar(255 * rgb.z(), 255 * rgb.y(), 255 * rgb.x());
    const double half = cell.size / 2;
    const cv::Point2d a = pixel(cell.centre.x() - half, cell.centre.y() + half);
    const cv::Point2d b = pixel(cell.centre.x() + half, cell.centre.y() - half);
    cv::rectangle(image, cv::Point(std::lround(a.x), std::lround(a.y)),
                  cv::Point(std::lround(b.x) - 1, std::lround(b.y) - 1), bgr, cv::FILLED);
  }
  if (with_truth) {
    // The outline of the true voxels in the height band, seen from above: the
    // edges of their columns that border no other.
    std::set<std::array<long, 2>> columns;
    for (const auto& p : options.truth) {
      if (!(p.z() >= options.min_z && p.z() <= options.max_z)) continue;
      const CellIndex c = indexOf(p, resolution);
      columns.insert({c[0], c[1]});
    }
    auto corner = [&](long i, long j) {
      const cv::Point2d q = pixel(i * resolution, j * resolution);
      return cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
    };
    for (const auto& [i, j] : columns) {
      if (!columns.count({i - 1, j}))
        cv::line(image, corner(i, j), corner(i, j + 1), kTruthOutlineColour);
      if (!columns.count({i + 1, j}))
        cv::line(image, corner(i + 1, j), corner(i + 1, j + 1), kTruthOutlineColour);
      if (!columns.count({i, j - 1}))
        cv::line(image, corner(i, j), corner(i + 1, j), kTruthOutlineColour);
      if (!columns.count({i, j + 1}))
        cv::line(image, corner(i, j + 1), corner(i + 1, j + 1), kTruthOutlineColour);
    }
  }
  for (size_t i = 1; i < options.path.size(); ++i) {
    const cv::Point2d a = pixel(options.path[i - 1].x(), options.path[i - 1].y());
    const cv::Point2d b = pixel(options.path[i].x(), options.path[i].y());
    cv::line(image, cv::Point(std::lround(a.x), std::lround(a.y)),
             cv::Point(std::lround(b.x), std::lround(b.y)), kPathColour, 2, cv::LINE_AA);
  }
  if (options.scale_bar_m > 0.0) {
    const int length = static_cast<int>(std::lround(options.scale_bar_m * scale));
    const cv::Point start(10, height - 12);
    cv::line(image, start, start + cv::Point(length, 0), kTextColour, 2);
    cv::putText(image, cv::format("%g m", options.scale_bar_m), start + cv::Point(length + 6, 5),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kTextColour, 1, cv::LINE_AA);
  }
  if (with_truth) {
    // The legend, under the title.
    const cv::Point at(10, 34);
    cv::rectangle(image, at + cv::Point(0, -9), at + cv::Point(10, 1), cv::Scalar(0, 200, 255),
                  cv::FILLED);
    cv::putText(image, "on a true surface (colour: height)", at + cv::Point(16, 0),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, kTextColour, 1, cv::LINE_AA);
    const cv::Point off_at = at + cv::Point(0, 15);
    cv::rectangle(image, off_at + cv::Point(0, -9), off_at + cv::Point(10, 1), kOffTruthColour,
                  cv::FILLED);
    cv::putText(
        image,
        cv::format("off the truth (no true voxel within %d)", options.truth_tolerance_voxels),
        off_at + cv::Point(16, 0), cv::FONT_HERSHEY_SIMPLEX, 0.4, kTextColour, 1, cv::LINE_AA);
    const cv::Point line_at = off_at + cv::Point(0, 15);
    cv::line(image, line_at + cv::Point(0, -4), line_at + cv::Point(10, -4), kTruthOutlineColour);
    cv::putText(image, "outline of the true surfaces; thick line: vehicle path",
                line_at + cv::Point(16, 0), cv::FONT_HERSHEY_SIMPLEX, 0.4, kTextColour, 1,
                cv::LINE_AA);
  }
  if (!options.title.empty()) {
    cv::putText(image, options.title, cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, kTextColour,
                1, cv::LINE_AA);
  }
  return image;
}

cv::Mat sideBySide(const std::vector<cv::Mat>& images) {
  int rows = 0;
  for (const auto& image : images) rows = std::max(rows, image.rows);
  std::vector<cv::Mat> row;
  for (const auto& image : images) {
    if (!row.empty()) row.push_back(cv::Mat(rows, 4, CV_8UC3, cv::Scalar(0, 0, 0)));
    cv::Mat padded;
    cv::copyMakeBorder(image, padded, 0, rows - image.rows, 0, 0, cv::BORDER_CONSTANT, kBackground);
    row.push_back(padded);
  }
  if (row.empty()) return cv::Mat();
  cv::Mat out;
  cv::hconcat(row, out);
  return out;
}

}  // namespace hdr_stereo::mapping
