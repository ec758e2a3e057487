# Recording and replaying runs: a bag written from the simulator core, played
# with `rosbag play --clock` into stereo_node and mapper_node (README,
# "Replaying bags"). Only this test uses the rosbag C++ API.
if(CATKIN_ENABLE_TESTING)
  find_package(rosbag REQUIRED)
  hdr_stereo_add_rostest_gtest(test_pipeline_bag_replay test/pipeline_bag_replay.test
    test/test_pipeline_bag_replay.cpp)
  if(TARGET test_pipeline_bag_replay)
    target_include_directories(test_pipeline_bag_replay SYSTEM PRIVATE ${rosbag_INCLUDE_DIRS})
    target_link_libraries(test_pipeline_bag_replay ${rosbag_LIBRARIES} hdr_stereo_eval)
    add_dependencies(test_pipeline_bag_replay stereo_node mapper_node)
  endif()
  # The same bag through launch/replay.launch (stereo and mapper nodelets).
  hdr_stereo_add_rostest(test/replay_launch.test
    DEPENDENCIES test_pipeline_bag_replay hdr_stereo_nodelets)
endif()
