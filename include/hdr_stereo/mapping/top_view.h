#pragma once

// A map seen from above, as an image (the paper's Fig. 7): occupied voxels as
// filled squares coloured by height (octomap_server's colours), the higher
// voxel on top, with the vehicle path and a scale bar. Given the ground truth,
// the true surfaces' outline is drawn and the voxels off it (no true voxel
// within the tolerance) are grey, with a legend.

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hdr_stereo::mapping {

// The world box a top view shows, margin included [m], and the height range its
// colours span [m]. Two maps drawn with one extent share scale, position and
// colours, so that they can be compared side by side.
struct TopViewExtent {
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  double z_min = 0.0, z_max = 1.0;
};

struct TopViewOptions {
  double pixels_per_m = 40.0;
  double margin_m = 1.0;              // around the map's and the path's extent
  std::vector<Eigen::Vector3d> path;  // vehicle positions [m], drawn as a line
  std::string title;                  // drawn at the top left
  double scale_bar_m = 4.0;           // length of the scale bar [m], 0: none
  // Only voxels whose centre lies in [min_z, max_z] [m] are drawn, e.g. to see
  // obstacles and walls under a roof and above the ground.
  double min_z = -std::numeric_limits<double>::infinity();
  double max_z = std::numeric_limits<double>::infinity();
  // The box to show; unset: the map's drawn voxels and the path, plus margin_m.
  std::optional<TopViewExtent> extent;
  // The true surfaces' voxel centres [m] (the simulator's visible-surface
  // voxels, at the map's resolution); empty: no outline, every voxel coloured.
  std::vector<Eigen::Vector3d> truth;
  int truth_tolerance_voxels = 1;  // a voxel this near a true one (every axis) is on it
};

// What renderTopView shows of this map with these options when no extent is set.
TopViewExtent topViewExtent(const octomap::OcTree& tree, const TopViewOptions& options);

// The smallest extent holding both.
TopViewExtent unite(const TopViewExtent& a, const TopViewExtent& b);

// World x points right in the image, world y up. An empty map gives an image
// of the path (or of 1 m x 1 m) only.
cv::Mat renderTopView(const octomap::OcTree& tree, const TopViewOptions& options = {});

// Images left to right on white, bottoms padded to the tallest, a thin black
// rule between them.
cv::Mat sideBySide(const std::vector<cv::Mat>& images);

}  // namespace hdr_stereo::mapping
