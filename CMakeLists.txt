cmake_minimum_required(VERSION 3.10)
project(hdr_stereo)

# C++17 is what Noetic's compilers (GCC 9) and Debian 12's (GCC 12) both give.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HDR_STEREO_WERROR "Treat compiler warnings as errors (the test command turns this on)" OFF)
option(HDR_STEREO_SANITIZE
  "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/run_tests --sanitize)" OFF)
option(HDR_STEREO_FUZZ "Build the libFuzzer targets in test/fuzz (needs clang)" OFF)
include(cmake/sanitize.cmake)
include(cmake/build_speed.cmake)

set(HDR_STEREO_CATKIN_COMPONENTS
  roscpp std_msgs std_srvs geometry_msgs sensor_msgs stereo_msgs visualization_msgs nav_msgs
  rosgraph_msgs tf2 tf2_ros tf2_eigen image_transport cv_bridge message_filters
  camera_info_manager dynamic_reconfigure diagnostic_updater nodelet pluginlib message_generation)
find_package(catkin REQUIRED COMPONENTS ${HDR_STEREO_CATKIN_COMPONENTS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d photo)
find_package(Eigen3 REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DC1394 REQUIRED libdc1394-2)
find_package(benchmark QUIET)

add_message_files(FILES ExposureInfo.msg ExposureLimits.msg DisparityStats.msg MapStats.msg)
add_service_files(FILES SaveMap.srv BoundingBoxQuery.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
generate_dynamic_reconfigure_options(cfg/Camera.cfg cfg/Stereo.cfg cfg/Mapper.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES hdr_stereo_core hdr_stereo_eval
  CATKIN_DEPENDS message_runtime roscpp std_msgs std_srvs geometry_msgs sensor_msgs stereo_msgs
    visualization_msgs nav_msgs rosgraph_msgs dynamic_reconfigure nodelet
  DEPENDS OpenCV EIGEN3 OCTOMAP)
# catkin_lint asks for include_directories(${catkin_INCLUDE_DIRS}) on every
# target; only the ROS adapters get them (target_include_directories in
# cmake/hdr_stereo_targets.cmake), so that the core library cannot include ROS.
#catkin_lint: ignore unused_catkin_include_dirs

include(cmake/hdr_stereo_targets.cmake)

# hdr_stereo_core: the ROS-free library (no ROS include, no ROS link) that holds
# all of the method. hdr_stereo_eval: the evaluation on the core (ground
# truth, run summaries, the experiment rig). hdr_stereo_ros: message conversions shared by the nodes.
# hdr_stereo_nodes: the node classes; hdr_stereo_nodelets: them as nodelets.
# Each module file adds its sources to these, and declares its node, tests and
# benchmarks, so that a module's build lives in one place.
hdr_stereo_add_core_library()
hdr_stereo_add_eval_library()
hdr_stereo_add_ros_library()
hdr_stereo_add_node_library()
hdr_stereo_add_nodelet_library()
# sim first: its two preset gtests are the longest (2.6 and 1.3 min under
# the sanitizers), and make -j starts tests in the order they are declared.
include(cmake/sim.cmake)
include(cmake/common.cmake)
include(cmake/exposure.cmake)
include(cmake/camera.cmake)
include(cmake/stereo.cmake)
include(cmake/mapping.cmake)
include(cmake/eval.cmake)
include(cmake/ros.cmake)
include(cmake/experiments.cmake)
include(cmake/bag.cmake)
include(cmake/rviz.cmake)
include(cmake/launch.cmake)
include(cmake/lint.cmake)
include(cmake/fuzz.cmake)
include(cmake/layout.cmake)
hdr_stereo_add_gtests_target()

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config scenes DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS src/nodes/end_launch_after.py src/nodes/make_dir_then.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
