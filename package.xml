<?xml version="1.0"?>
<package format="3">
  <name>hdr_stereo</name>
  <version>0.1.0</version>
  <description>
    High dynamic range stereo for mobile robots (Hrabar, Corke and Bosse, ICRA 2009):
    exposure bracketing between adaptively probed limits, SAD block matching with a
    texture confidence, and fusion of all exposures into a log-odds OctoMap through
    tf2 poses. Ships a simulated HDR stereo camera as the default backend.
  </description>
  <maintainer email="hdr_stereo@example.com">hdr_stereo developers</maintainer>
  <license>BSD</license>
  <url type="website">https://github.com/hdr-stereo/hdr_stereo</url>
  <url type="repository">https://github.com/hdr-stereo/hdr_stereo</url>
  <url type="bugtracker">https://github.com/hdr-stereo/hdr_stereo/issues</url>
  <author>hdr_stereo developers</author>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>stereo_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>camera_info_manager</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>octomap</depend>
  <depend>libopencv-dev</depend>
  <depend>eigen</depend>
  <depend>libdc1394-dev</depend>
  <depend>yaml-cpp</depend>

  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- tools/make_figures draws doc/results with it -->
  <exec_depend>python3-matplotlib</exec_depend>

  <!-- roslaunch-check of every launch file -->
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rosbag</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <!-- interop tests on the packages users combine with ours -->
  <test_depend>stereo_image_proc</test_depend>
  <test_depend>image_proc</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml" />
    <nodelet plugin="${prefix}/config/soak_monitor_nodelet.xml" />
  </export>
</package>
