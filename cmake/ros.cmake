# ros: the adapter library between ROS messages and core types, used by all nodes.
target_sources(hdr_stereo_ros PRIVATE
  src/ros/parameters.cpp
  src/ros/frame_memory.cpp
  src/ros/camera_info_conversion.cpp
  src/ros/exposure_feedback.cpp
  src/ros/launch_end.cpp)

# Bad input to the nodes: bad start parameters, cut map files, a
# kill -9 during save_map, refused reconfigures. Starts stereo and mapper nodes itself.
hdr_stereo_add_rostest_gtest(test_node_bad_input test/node_bad_input.test
  test/test_node_bad_input.cpp)
if(TARGET test_node_bad_input)
  add_dependencies(test_node_bad_input stereo_node mapper_node camera_node)
  target_compile_definitions(test_node_bad_input PRIVATE
    HDR_STEREO_STEREO_NODE="$<TARGET_FILE:stereo_node>"
    HDR_STEREO_MAPPER_NODE="$<TARGET_FILE:mapper_node>"
    HDR_STEREO_CAMERA_NODE="$<TARGET_FILE:camera_node>")
endif()
