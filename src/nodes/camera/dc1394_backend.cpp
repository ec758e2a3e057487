// Parameters of the dc1394 backend, checked at start; the names follow
// camera1394 (guid, video_mode, frame_rate, iso_speed, format7_*).
#include <algorithm>
#include <stdexcept>

#include "backend.h"
#include "hdr_stereo/ros/parameters.h"

namespace hdr_stereo_ros {

Backend makeDc1394Backend(const ros::NodeHandle& pnh) {
  return makeDc1394Backend(
      pnh, hdr_stereo::camera::makeLibdc1394Bus(), [] { return ros::WallTime::now().toSec(); },
      [](double s) {
        if (s > 0.0) ros::WallDuration(s).sleep();
      });
}

Backend makeDc1394Backend(const ros::NodeHandle& pnh,
                          std::unique_ptr<hdr_stereo::camera::Dc1394Bus> bus,
                          hdr_stereo::camera::Dc1394StereoCamera::Clock clock,
                          hdr_stereo::camera::Dc1394StereoCamera::Sleep sleep) {
  using hdr_stereo_ros::boundedParam;
  hdr_stereo::camera::Dc1394Options options;
  options.left_guid = hdr_stereo_ros::typedParam(pnh, "left_guid", std::string(""));
  options.right_guid = hdr_stereo_ros::typedParam(pnh, "right_guid", std::string(""));
  options.guid = hdr_stereo_ros::typedParam(pnh, "guid", std::string(""));
  options.interleaved = hdr_stereo_ros::typedParam(pnh, "interleaved", options.interleaved);
  options.interleaved_first_is_left = hdr_stereo_ros::typedParam(pnh, "interleaved_first_is_left",
                                                                 options.interleaved_first_is_left);
  options.bayer_pattern =
      hdr_stereo_ros::choiceParam(pnh, "bayer_pattern", options.bayer_pattern,
                                  {"auto", "none", "rggb", "gbrg", "grbg", "bggr"});
  options.embedded_frame_info =
      hdr_stereo_ros::typedParam(pnh, "embedded_frame_info", options.embedded_frame_info);
  options.load_factory_defaults =
      hdr_stereo_ros::typedParam(pnh, "load_factory_defaults", options.load_factory_defaults);
  options.external_trigger =
      hdr_stereo_ros::typedParam(pnh, "external_trigger", options.external_trigger);
  options.trigger_source =
      boundedParam(pnh, "trigger_source", options.trigger_source, 0, 3, "(trigger input)");
  options.trigger_rising_edge =
      hdr_stereo_ros::typedParam(pnh, "trigger_rising_edge", options.trigger_rising_edge);
  options.video_mode = hdr_stereo_ros::choiceParam(pnh, "video_mode", options.video_mode,
                                                   hdr_stereo::camera::dc1394VideoModeNames());
  options.frame_rate = boundedParam(pnh, "frame_rate", options.frame_rate, 0.1, 240.0, "Hz");
  options.format7_roi.left = boundedParam(pnh, "format7_x_offset", 0, 0, 8192, "pixels");
  options.format7_roi.top = boundedParam(pnh, "format7_y_offset", 0, 0, 8192, "pixels");
  options.format7_roi.width = boundedParam(pnh, "format7_roi_width", 0, 0, 8192, "pixels");
  options.format7_roi.height = boundedParam(pnh, "format7_roi_height", 0, 0, 8192, "pixels");
  options.format7_color_coding =
      hdr_stereo_ros::choiceParam(pnh, "format7_color_coding", options.format7_color_coding,
                                  {"mono8", "mono16", "raw8", "raw16"});
  options.format7_packet_size =
      boundedParam(pnh, "format7_packet_size", options.format7_packet_size, 0, 8192,
                   "bytes (0: auto, from frame_rate and the bus bandwidth)");
  options.iso_speed = boundedParam(pnh, "iso_speed", options.iso_speed, 100, 800, "Mb/s");
  options.dma_buffers = boundedParam(pnh, "dma_buffers", options.dma_buffers, 1, 32, "frames");
  options.max_consecutive_failures = boundedParam(
      pnh, "max_consecutive_failures", options.max_consecutive_failures, 1, 1000, "frames");
  options.retry_period_s =
      boundedParam(pnh, "retry_period", options.retry_period_s, 0.1, 60.0, "s");
  options.shutter_delay_frames =
      boundedParam(pnh, "shutter_delay_frames", options.shutter_delay_frames, 0, 30, "frames");
  options.gain_delay_frames =
      boundedParam(pnh, "gain_delay_frames", options.gain_delay_frames, 0, 30, "frames");
  options.measure_response_delay =
      hdr_stereo_ros::typedParam(pnh, "measure_response_delay", options.measure_response_delay);
  options.raw_shutter_min_s =
      boundedParam(pnh, "raw_shutter_min", options.raw_shutter_min_s, 1e-7, 10.0, "s");
  options.raw_shutter_max_s = boundedParam(pnh, "raw_shutter_max", options.raw_shutter_max_s, 0.0,
                                           10.0, "s (0: one frame)");
  options.raw_gain_min_db =
      boundedParam(pnh, "raw_gain_min", options.raw_gain_min_db, -40.0, 60.0, "dB");
  options.raw_gain_max_db =
      boundedParam(pnh, "raw_gain_max", options.raw_gain_max_db, -40.0, 60.0, "dB");
  const std::string error = options.validate();
  if (!error.empty()) throw hdr_stereo_ros::ParameterError("dc1394 backend: " + error);

  Backend backend;
  try {
    auto camera = std::make_unique<hdr_stereo::camera::Dc1394StereoCamera>(
        options, std::move(bus), std::move(clock), std::move(sleep));
    backend.dc1394 = camera.get();
    backend.camera = std::move(camera);
  } catch (const std::invalid_argument& e) {
    throw hdr_stereo_ros::ParameterError(e.what());
  }
  // The scheduler counts the delay from the stamp of the frame a command
  // followed, as the backend does: the later feature's delay, in periods.
  backend.response_delay_s =
      std::max(options.shutter_delay_frames, options.gain_delay_frames) / options.frame_rate;
  backend.hardware_id = "dc1394 " + (options.interleaved ? "guid " + options.guid
                                                         : "left " + options.left_guid + " right " +
                                                               options.right_guid);
  return backend;
}

}  // namespace hdr_stereo_ros
