# camera: the stereo camera interface, its backends (sim, dc1394) and camera_node.
target_sources(hdr_stereo_nodes PRIVATE
  src/nodes/camera/camera_driver.cpp
  src/nodes/camera/sim_clock.cpp
  src/nodes/camera/camera_diagnostics.cpp
  src/nodes/camera/exposure_messages.cpp
  src/nodes/camera/stereo_camera_info.cpp
  src/nodes/camera/sim_backend.cpp
  src/nodes/camera/rig_tf.cpp
  src/nodes/camera/dc1394_backend.cpp)
target_sources(hdr_stereo_nodelets PRIVATE src/nodes/camera/camera_nodelet.cpp)
hdr_stereo_add_node(camera_node src/nodes/camera_node.cpp)
target_link_libraries(camera_node hdr_stereo_nodes)

hdr_stereo_add_rostest_gtest(test_camera_info_contents test/camera_node_camera_info.test
  test/test_camera_info_contents.cpp)

# camera_node on the simulator: frames, camera infos, pose on tf and /clock
# (hztest in simulated time), and the closed exposure loop with the lamp
# (N from stereo_node).
hdr_stereo_add_rostest_gtest(test_camera_node_sim test/camera_node_sim.test
  test/test_camera_node_sim.cpp)
hdr_stereo_add_rostest_gtest(test_camera_node_lamp test/camera_node_lamp.test
  test/test_camera_node_lamp.cpp)
hdr_stereo_add_rostest(test/camera_node_lamp_adaptive.test
  DEPENDENCIES camera_node stereo_node test_camera_node_lamp)

# camera, dc1394 backend (IIDC cameras through libdc1394). Only
# src/camera/dc1394_libdc1394.cpp includes <dc1394/dc1394.h>; the rest is tested
# against a fake bus.
target_sources(hdr_stereo_core PRIVATE
  src/camera/capture_recovery.cpp
  src/camera/sim_camera_faults.cpp
  src/camera/dc1394_options.cpp
  src/camera/dc1394_open.cpp
  src/camera/dc1394_format7.cpp
  src/camera/dc1394_frame_period.cpp
  src/camera/dc1394_camera_state.cpp
  src/camera/dc1394_capture.cpp
  src/camera/dc1394_frame.cpp
  src/camera/dc1394_delay_measurement.cpp
  src/camera/dc1394_exposure.cpp
  src/camera/dc1394_stereo_camera.cpp
  src/camera/dc1394_libdc1394.cpp
  src/camera/feature_delay_line.cpp)
hdr_stereo_add_gtest(test_camera_dc1394_libdc1394 test/test_camera_dc1394_libdc1394.cpp)
hdr_stereo_add_gtest(test_camera_dc1394_options test/test_camera_dc1394_options.cpp)
hdr_stereo_add_gtest(test_camera_dc1394 test/test_camera_dc1394.cpp)
hdr_stereo_add_gtest(test_camera_dc1394_pair test/test_camera_dc1394_pair.cpp)
# Shutter and gain delays apart: the faster feature held back.
hdr_stereo_add_gtest(test_camera_feature_delay_line test/test_camera_feature_delay_line.cpp)
# The simulator's injected camera faults through CaptureRecovery, on scene time.
hdr_stereo_add_gtest(test_sim_camera_faults test/test_sim_camera_faults.cpp)
# camera_node with backend:=dc1394 and no such cameras: no images, a clear error
# naming the GUIDs, and still up retrying.
hdr_stereo_add_rostest_gtest(test_camera_dc1394_no_device test/camera_node_no_device.test
  test/test_camera_dc1394_no_device.cpp)
# camera_node's driver on the fake IIDC bus: a camera stalled mid-run is
# reopened within max_consecutive_failures capture timeouts, and diagnostics say so.
if(CATKIN_ENABLE_TESTING)
  # The driver's classes come from hdr_stereo_nodes (compiled once, as camera_node uses them).
  add_executable(fake_dc1394_camera_node test/fake_dc1394_camera_node.cpp)
  hdr_stereo_configure(fake_dc1394_camera_node)
  target_include_directories(fake_dc1394_camera_node PRIVATE ${PROJECT_SOURCE_DIR}/src/nodes)
  target_link_libraries(fake_dc1394_camera_node hdr_stereo_nodes)
endif()
hdr_stereo_add_rostest_gtest(test_camera_node_dc1394_stall test/camera_node_dc1394_stall.test
  test/test_camera_node_dc1394_stall.cpp)
if(TARGET test_camera_node_dc1394_stall)
  add_dependencies(test_camera_node_dc1394_stall fake_dc1394_camera_node)
endif()
# The same fake bus, no delays configured: the delays the backend measures on
# opening reach the scheduler (ExposureInfo DELAY_MEASURED, consecutive probes).
hdr_stereo_add_rostest_gtest(test_camera_node_dc1394_delay test/camera_node_dc1394_delay.test
  test/test_camera_node_dc1394_delay.cpp)
if(TARGET test_camera_node_dc1394_delay)
  add_dependencies(test_camera_node_dc1394_delay fake_dc1394_camera_node)
endif()
# Two Format7 pairs on fake 400 Mb/s buses: 640x480 at 25 Hz streams, at 80 Hz
# the node says which packet size and bandwidth it needed and what fits.
hdr_stereo_add_rostest_gtest(test_camera_node_dc1394_bandwidth
  test/camera_node_dc1394_bandwidth.test test/test_camera_node_dc1394_bandwidth.cpp)
if(TARGET test_camera_node_dc1394_bandwidth)
  add_dependencies(test_camera_node_dc1394_bandwidth fake_dc1394_camera_node)
endif()
# The calibration path (doc/vehicle.md) on the same fake bus: fixed exposure,
# the calibrator's topics, set_camera_info writing the camera_info URLs' YAML.
hdr_stereo_add_rostest(test/camera_node_calibration.test DEPENDENCIES fake_dc1394_camera_node)
# camera_node on the simulator with injected camera faults (~fault_*): dropped
# frames, a stall, a disconnect and reconnect, exposure commands not taken;
# one launch file per fault, one test executable.
hdr_stereo_add_rostest_gtest(test_camera_node_faults test/camera_node_fault_drop.test
  test/test_camera_node_faults.cpp)
if(TARGET test_camera_node_faults)
  add_dependencies(test_camera_node_faults camera_node)
  target_compile_definitions(test_camera_node_faults PRIVATE
    HDR_STEREO_CAMERA_NODE="$<TARGET_FILE:camera_node>")
endif()
foreach(fault stall disconnect exposure)
  hdr_stereo_add_rostest(test/camera_node_fault_${fault}.test
    DEPENDENCIES camera_node test_camera_node_faults)
endforeach()
# A connected stereo node that sends no disparity_stats does not stall the sim camera.
hdr_stereo_add_rostest(test/camera_node_silent_stereo.test DEPENDENCIES camera_node stereo_node)
