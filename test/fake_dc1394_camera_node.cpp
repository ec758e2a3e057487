// camera_node's driver on the fake IIDC bus (fake_dc1394_bus.h) in wall-clock
// time, for rostests of what the node does when real cameras misbehave: two
// cameras, and ~stall_after seconds after start another program switches the
// right camera's transmission off (a stall the node can only get out of by
// reopening, which resets transmission; ~stall_after 0: never). ~fake_*
// parameters set the cameras' scene level, response delays, image size, and
// whether they have a FRAME_RATE feature (Format7 pairs on one bus).
#include <ros/ros.h>

#include <chrono>
#include <thread>

#include "camera/camera_driver.h"
#include "fake_dc1394_bus.h"
#include "hdr_stereo/ros/parameters.h"

int main(int argc, char** argv) {
  using namespace hdr_stereo::camera;
  ros::init(argc, argv, "camera_node");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  fake::FakeClock clock;
  clock.now = [] { return ros::WallTime::now().toSec(); };
  clock.sleep = [](double s) {
    if (s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
  };
  auto state = std::make_shared<fake::FakeBus::State>();
  state->clock = &clock;
  const double stall_after = pnh.param("stall_after", 3.0);
  // A scene whose level follows the exposure, and the cameras' own response
  // delays, for the delay measurement's test (0: a constant grey level).
  const double level_per_exposure = pnh.param("fake_level_per_exposure", 0.0);
  const int shutter_delay = pnh.param("fake_shutter_delay_frames", 1);
  const int gain_delay = pnh.param("fake_gain_delay_frames", 1);
  const int width = pnh.param("fake_width", 160);
  const int height = pnh.param("fake_height", 120);
  const bool frame_rate_feature = pnh.param("fake_frame_rate_feature", false);
  for (const std::string name : {"left_guid", "right_guid"}) {
    const auto guid = parseDc1394Guid(pnh.param<std::string>(name, ""));
    if (!guid) {
      ROS_FATAL("fake_dc1394_camera_node: ~%s must be a GUID", name.c_str());
      return 1;
    }
    auto camera = fake::absoluteCamera(*guid, name == "left_guid" ? 60 : 80);
    camera->clock = &clock;
    camera->width = width;
    camera->height = height;
    if (frame_rate_feature) {
      Dc1394FeatureInfo rate = fake::absoluteFeature(1, 4095, 1.0, 240.0);
      rate.on_off_capable = true;
      camera->features[Dc1394Feature::kFrameRate] = rate;
      camera->absolute_value[Dc1394Feature::kFrameRate] = 240.0;
    }
    camera->level_per_exposure = level_per_exposure;
    camera->shutter_delay_frames = shutter_delay;
    camera->gain_delay_frames = gain_delay;
    if (name == "right_guid" && stall_after > 0.0) {
      camera->transmission_off_at_s = clock.now() + stall_after;
    }
    state->cameras.push_back(camera);
  }
  try {
    hdr_stereo_ros::CameraDriver driver(nh, pnh, [&](const ros::NodeHandle& private_nh) {
      return hdr_stereo_ros::makeDc1394Backend(private_nh, std::make_unique<fake::FakeBus>(state),
                                               clock.now, clock.sleep);
    });
    driver.spin();
  } catch (const hdr_stereo_ros::ParameterError& error) {
    ROS_FATAL("%s", error.what());
    return 1;
  }
  return 0;
}
