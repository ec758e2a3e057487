#pragma once

// Waiting in the rostest clients: callbacks are served on the test's own
// thread (ros::spinOnce), so a wait is a spin loop bounded in wall time. Wall
// time, not ros::Time: several tests run on a simulated clock that may stop.

#include <ros/ros.h>

#include <functional>

namespace hdr_stereo::test {

// Serves callbacks until `done()` holds or `timeout_s` of wall time passed;
// returns `done()` at the end. `done` is checked after each spin, so a
// condition met by the last callback counts.
inline bool spinUntil(const std::function<bool()>& done, double timeout_s,
                      double period_s = 0.005) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    if (done()) return true;
    ros::WallDuration(period_s).sleep();
  }
  return done();
}

// Serves callbacks for `seconds` of wall time (a test that observes a node
// for a fixed span: how many frames, which reports).
inline void spinFor(double seconds, double period_s = 0.005) {
  spinUntil([] { return false; }, seconds, period_s);
}

}  // namespace hdr_stereo::test
