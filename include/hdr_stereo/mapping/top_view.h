#pragma once

// A map seen from above, as an image (the paper's Fig. 7): occupied voxels as
// filled squares coloured by height (octomap_server's colours), the higher
// voxel on top, with the vehicle path and a scale bar.

#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <limits>
#include <string>
#include <vector>

namespace hdr_stereo::mapping {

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
};

// World x points right in the image, world y up. An empty map gives an image
// of the path (or of 1 m x 1 m) only.
cv::Mat renderTopView(const octomap::OcTree& tree, const TopViewOptions& options = {});

}  // namespace hdr_stereo::mapping
