#include "hdr_stereo/stereo/speckle_filter.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace hdr_stereo {
namespace stereo {

int32_t SpeckleFilter::newLabel() {
  const int32_t label = static_cast<int32_t>(parent_.size());
  parent_.push_back(label);
  size_.push_back(0);
  return label;
}

int32_t SpeckleFilter::root(int32_t label) {
  int32_t r = label;
  while (parent_[r] != r) r = parent_[r];
  // Path compression: later look-ups of this chain take one step.
  while (parent_[label] != r) {
    const int32_t next = parent_[label];
    parent_[label] = r;
    label = next;
  }
  return r;
}

// The smaller root stays the root, so that every label's parent is smaller than
// the label itself and one pass in label order resolves all roots.
void SpeckleFilter::merge(int32_t a, int32_t b) {
  a = root(a);
  b = root(b);
  if (a < b) {
    parent_[b] = a;
  } else if (b < a) {
    parent_[a] = b;
  }
}

void SpeckleFilter::apply(cv::Mat& disparity, int16_t invalid, int max_speckle_size, int max_diff) {
  if (disparity.type() != CV_16SC1) {
    throw std::invalid_argument("speckle filter: disparity must be CV_16SC1");
  }
  const int width = disparity.cols;
  const int height = disparity.rows;
  labels_.resize(static_cast<size_t>(width) * height);
  parent_.clear();
  size_.clear();
  newLabel();  // label 0: invalid pixels, no region

  // Pass 1: provisional labels from the left and upper neighbours, joined when
  // both connect; counts per provisional label.
  for (int y = 0; y < height; ++y) {
    const int16_t* row = disparity.ptr<int16_t>(y);
    const int16_t* up = y > 0 ? disparity.ptr<int16_t>(y - 1) : nullptr;
    int32_t* labels = labels_.data() + static_cast<size_t>(width) * y;
    const int32_t* labels_up = labels - width;
    for (int x = 0; x < width; ++x) {
      const int d = row[x];
      if (d == invalid) {
        labels[x] = 0;
        continue;
      }
      int32_t label = 0;
      if (x > 0 && labels[x - 1] != 0 && std::abs(d - row[x - 1]) <= max_diff) {
        label = labels[x - 1];
      }
      if (up != nullptr && labels_up[x] != 0 && std::abs(d - up[x]) <= max_diff) {
        if (label == 0) {
          label = labels_up[x];
        } else if (label != labels_up[x]) {
          merge(label, labels_up[x]);
        }
      }
      if (label == 0) label = newLabel();
      labels[x] = label;
      ++size_[label];
    }
  }

  // Pass 2: every label to its root (parents are smaller, so already resolved),
  // sizes summed into the roots; then per label whether its region goes.
  const int32_t count = static_cast<int32_t>(parent_.size());
  for (int32_t label = 1; label < count; ++label) {
    const int32_t r = parent_[parent_[label]];
    parent_[label] = r;
    if (r != label) size_[r] += size_[label];
  }
  removed_.assign(count, 0);
  for (int32_t label = 1; label < count; ++label) {
    removed_[label] = size_[parent_[label]] <= max_speckle_size ? 1 : 0;
  }

  // Pass 3: small regions invalid (label 0, the invalid pixels, is never removed).
  for (int y = 0; y < height; ++y) {
    int16_t* row = disparity.ptr<int16_t>(y);
    const int32_t* labels = labels_.data() + static_cast<size_t>(width) * y;
    for (int x = 0; x < width; ++x) {
      if (removed_[labels[x]]) row[x] = invalid;
    }
  }
}

}  // namespace stereo
}  // namespace hdr_stereo
