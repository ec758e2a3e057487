#include "hdr_stereo/ros/stereo_config.h"

#include <algorithm>
#include <sstream>

#include "hdr_stereo/ros/parameters.h"
#include "hdr_stereo/stereo/matcher_ranges.h"

namespace hdr_stereo_ros {

std::string sanitizeStereoConfig(hdr_stereo::StereoConfig& config) {
  namespace ranges = hdr_stereo::stereo::ranges;
  const auto lo = hdr_stereo::StereoConfig::__getMin__();
  const auto hi = hdr_stereo::StereoConfig::__getMax__();
  std::ostringstream changes;
  if (!ranges::isOddWindow(config.correlation_window_size)) {
    changes << "~correlation_window_size = " << config.correlation_window_size
            << " must be odd in [" << lo.correlation_window_size << ", "
            << hi.correlation_window_size << "] pixels";
    config.correlation_window_size |= 1;
    changes << "; ";
  }
  if (!ranges::isOddWindow(config.prefilter_size)) {
    changes << "~prefilter_size = " << config.prefilter_size << " must be odd in ["
            << lo.prefilter_size << ", " << hi.prefilter_size << "] pixels";
    config.prefilter_size |= 1;
    changes << "; ";
  }
  if (!ranges::isDisparityMultiple(config.disparity_range)) {
    changes << "~disparity_range = " << config.disparity_range << " must be a multiple of "
            << ranges::kDisparityStep << " in [" << lo.disparity_range << ", " << hi.disparity_range
            << "] pixels";
    config.disparity_range = ranges::disparityMultipleBelow(config.disparity_range);
    changes << "; ";
  }
  const int window = config.correlation_window_size;
  const int max_cap = ranges::maxPrefilterCap(window);
  if (config.prefilter_cap > max_cap) {
    changes << "~prefilter_cap = " << config.prefilter_cap << " must lie in [" << lo.prefilter_cap
            << ", " << max_cap << "] grey levels for window " << window << "; ";
    config.prefilter_cap = max_cap;
  }
  if (config.saturation_level <= config.black_level) {
    changes << "~saturation_level = " << config.saturation_level
            << " must lie above ~black_level = " << config.black_level;
    config.saturation_level = config.black_level + 1;
    changes << "; ";
  }
  return changes.str();
}

hdr_stereo::stereo::MatcherParams toMatcherParams(const hdr_stereo::StereoConfig& config,
                                                  int threads) {
  hdr_stereo::stereo::MatcherParams params;
  params.prefilter = config.prefilter_type == 1 ? hdr_stereo::stereo::Prefilter::kNormalizedResponse
                                                : hdr_stereo::stereo::Prefilter::kXSobel;
  params.prefilter_size = config.prefilter_size;
  params.prefilter_cap = config.prefilter_cap;
  params.window_size = config.correlation_window_size;
  params.min_disparity = config.min_disparity;
  params.num_disparities = config.disparity_range;
  params.texture_threshold = config.texture_threshold;
  params.uniqueness_ratio = config.uniqueness_ratio;
  params.speckle_size = config.speckle_size;
  params.speckle_range = config.speckle_range;
  params.left_right_check = config.left_right_check;
  params.left_right_max_diff = config.left_right_max_diff;
  params.subpixel = config.subpixel;
  params.border_search = config.border_search;
  params.drop_narrow_runs = config.drop_narrow_runs;
  params.min_border_disparities = std::min(config.min_border_disparities, config.disparity_range);
  params.black_level = config.black_level;
  params.saturation_level = config.saturation_level;
  params.max_clipped_fraction = config.max_clipped_fraction;
  params.threads = threads;
  return params;
}

hdr_stereo::StereoConfig startStereoConfig(const ros::NodeHandle& nh) {
  const auto def = hdr_stereo::StereoConfig::__getDefault__();
  const auto lo = hdr_stereo::StereoConfig::__getMin__();
  const auto hi = hdr_stereo::StereoConfig::__getMax__();
  hdr_stereo::StereoConfig c = def;
#define HDR_STEREO_BOUNDED(name, unit) \
  c.name = boundedParam(nh, #name, def.name, lo.name, hi.name, unit)
  HDR_STEREO_BOUNDED(prefilter_type, "(0 xsobel, 1 normalized_response)");
  HDR_STEREO_BOUNDED(prefilter_size, "pixels");
  HDR_STEREO_BOUNDED(prefilter_cap, "grey levels");
  HDR_STEREO_BOUNDED(correlation_window_size, "pixels");
  HDR_STEREO_BOUNDED(min_disparity, "pixels");
  HDR_STEREO_BOUNDED(disparity_range, "pixels");
  HDR_STEREO_BOUNDED(texture_threshold, "confidence units");
  HDR_STEREO_BOUNDED(uniqueness_ratio, "%");
  HDR_STEREO_BOUNDED(speckle_size, "pixels");
  HDR_STEREO_BOUNDED(speckle_range, "pixels");
  HDR_STEREO_BOUNDED(left_right_max_diff, "pixels");
  HDR_STEREO_BOUNDED(min_border_disparities, "pixels");
  HDR_STEREO_BOUNDED(black_level, "grey levels");
  HDR_STEREO_BOUNDED(saturation_level, "grey levels");
  HDR_STEREO_BOUNDED(max_clipped_fraction, "");
#undef HDR_STEREO_BOUNDED
  c.left_right_check = typedParam(nh, "left_right_check", def.left_right_check);
  c.subpixel = typedParam(nh, "subpixel", def.subpixel);
  c.border_search = typedParam(nh, "border_search", def.border_search);
  c.drop_narrow_runs = typedParam(nh, "drop_narrow_runs", def.drop_narrow_runs);
  // What a reconfigure would adjust (an even window, a range not a multiple
  // of 16) is refused at start: the user's value is never silently changed.
  hdr_stereo::StereoConfig adjusted = c;
  const std::string changes = sanitizeStereoConfig(adjusted);
  if (!changes.empty()) throw ParameterError("stereo parameters refused: " + changes);
  // Constraints beyond a range: the matcher's own check names the parameter.
  const std::string error = toMatcherParams(c, 0).validate();
  if (!error.empty()) {
    throw ParameterError("stereo parameters: " + error +
                         " (window_size is ~correlation_window_size, num_disparities is"
                         " ~disparity_range)");
  }
  return c;
}

}  // namespace hdr_stereo_ros
