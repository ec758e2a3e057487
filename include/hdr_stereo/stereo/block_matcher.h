#pragma once

// SAD block matching with a per-pixel texture-energy confidence (the paper's
// stereo step, after SVS): on a rectified 8-bit pair, the disparity of every
// left pixel whose correlation window has enough texture and a unique best match.
//
// Confidence unit: texture energy = sum over the correlation window of the
// absolute prefiltered response |x-Sobel (or normalized response), capped at
// prefilter_cap| [grey levels x pixels]. It is the quantity OpenCV StereoBM
// thresholds with textureThreshold, so texture_threshold keeps stereo_image_proc's
// meaning. A patch of one grey level scores 0; so does a patch whose pixels are
// mostly clipped (black or saturated), since clipped pixels carry no scene detail.

#include <opencv2/core.hpp>

#include <array>
#include <string>

#include "hdr_stereo/common/enum_names.h"
#include "hdr_stereo/stereo/speckle_filter.h"

namespace hdr_stereo::stereo {

enum class Prefilter {
  kXSobel,              // 3x3 horizontal Sobel, as StereoBM's default (stereo_image_proc)
  kNormalizedResponse,  // pixel minus its prefilter_size mean, as StereoBM's other choice
};

// The SAD kernel's instruction set. Every path gives bit-identical disparities
// and confidences; they differ only in speed.
enum class SadKernel {
  kAuto,      // HDR_STEREO_SAD_KERNEL (auto, portable, sse2, avx2, avx512, neon) if set, else the
              // fastest
  kPortable,  // plain C++, any CPU
  kSse2,      // x86-64 baseline
  kAvx2,      // chosen at run time on CPUs that have it; the build stays plain x86-64
  kAvx512,    // AVX-512BW, likewise; disparity counts not a multiple of 32 run the AVX2 loop
  kNeon,      // AArch64 Advanced SIMD (part of every AArch64 CPU)
};

inline constexpr std::array kSadKernelNames{
    common::EnumName<SadKernel>{SadKernel::kAuto, "auto"},
    common::EnumName<SadKernel>{SadKernel::kPortable, "portable"},
    common::EnumName<SadKernel>{SadKernel::kSse2, "sse2"},
    common::EnumName<SadKernel>{SadKernel::kAvx2, "avx2"},
    common::EnumName<SadKernel>{SadKernel::kAvx512, "avx512"},
    common::EnumName<SadKernel>{SadKernel::kNeon, "neon"},
};

// Whether this build and CPU can run the kernel (kAuto: always).
bool sadKernelAvailable(SadKernel kernel);
// What kAuto (or a named kernel) runs; throws std::invalid_argument when the
// kernel, or the one HDR_STEREO_SAD_KERNEL names, is not available or unknown.
SadKernel resolveSadKernel(SadKernel requested);
const char* sadKernelName(SadKernel kernel);

struct MatcherParams {
  int window_size = 15;      // correlation window width, odd, 5..21 [pixels]
  int min_disparity = 0;     // first disparity searched, -128..128 [pixels]
  int num_disparities = 64;  // disparities searched, multiple of 16, 16..256 [pixels]
  Prefilter prefilter = Prefilter::kXSobel;
  int prefilter_size = 9;           // normalized-response window, odd, 5..255 [pixels]
  int prefilter_cap = 31;           // bound on the prefiltered response, 1..63 [grey levels]
  double texture_threshold = 10.0;  // minimum confidence of a valid match [confidence units]
  double uniqueness_ratio = 15.0;   // best SAD must beat every non-neighbour by this [%]
  bool left_right_check = true;     // keep only matches the right image agrees with
  int left_right_max_diff = 1;      // allowed left-right disagreement [pixels]
  bool subpixel = true;             // equiangular (V) fit of the SAD minimum
  int speckle_size = 100;           // reject connected regions smaller than this [pixels], 0: off
  double speckle_range = 1.0;       // max disparity step inside one region [pixels]
  // Left-border columns (where StereoBM gives up) searched over the disparities
  // whose window fits in the right image, if at least min_border_disparities do.
  bool border_search = true;
  // Row runs of valid matches narrower than the window dropped (narrow_run_filter.h).
  bool drop_narrow_runs = true;
  int min_border_disparities = 16;    // [pixels], 2..num_disparities
  int black_level = 4;                // pixels <= this are clipped black [grey levels]
  int saturation_level = 251;         // pixels >= this are saturated [grey levels]
  double max_clipped_fraction = 0.5;  // confidence 0 if more of the window is clipped [0..1]
  int threads = 0;                    // row bands matched in parallel; 0: cv::getNumThreads()
  SadKernel sad_kernel = SadKernel::kAuto;

  // Empty when usable, else what is wrong, naming the field and its allowed range.
  std::string validate() const;
  int maxDisparity() const { return min_disparity + num_disparities - 1; }
};

// One matched pair. Disparity d = u_left - u_right of the left pixel.
struct DisparityImage {
  cv::Mat disparity;   // CV_32FC1 [pixels]; NaN where no valid match
  cv::Mat confidence;  // CV_32FC1 texture energy [confidence units], >= 0 everywhere
};

// The matcher keeps its scratch buffers between frames; one instance per thread.
class BlockMatcher {
 public:
  explicit BlockMatcher(const MatcherParams& params = MatcherParams());

  // Throws std::invalid_argument when params.validate() fails or the SAD kernel
  // is not available (resolveSadKernel).
  void setParams(const MatcherParams& params);
  const MatcherParams& params() const { return params_; }
  // The SAD kernel that runs (params().sad_kernel resolved).
  SadKernel sadKernel() const { return kernel_; }

  // left, right: CV_8UC1 of the same size, rectified. Throws std::invalid_argument
  // on other types, mismatched sizes, or images smaller than the window.
  void compute(const cv::Mat& left, const cv::Mat& right, DisparityImage& result);
  DisparityImage compute(const cv::Mat& left, const cv::Mat& right);

 private:
  MatcherParams params_;
  SadKernel kernel_ = SadKernel::kPortable;  // params_.sad_kernel resolved
  cv::Mat left_prefiltered_, right_prefiltered_, right_padded_, left_clipped_;
  cv::Mat disparity16_;  // 16 x disparity, as StereoBM
  SpeckleFilter speckle_filter_;
};

}  // namespace hdr_stereo::stereo
