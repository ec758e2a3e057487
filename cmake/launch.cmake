# Every launch file checked by roslaunch-check in the test run (syntax,
# includes, declared dependencies, node executables present).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  file(GLOB HDR_STEREO_LAUNCH_FILES RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/launch/*.launch)
  foreach(file ${HDR_STEREO_LAUNCH_FILES})
    set(options "")
    # Arguments without a default, which the user (or scripts/soak) gives:
    # replay.launch's bag, soak.launch's scene.
    if(file STREQUAL "launch/replay.launch" OR file STREQUAL "launch/soak.launch")
      set(options IGNORE_UNSET_ARGS)
    endif()
    roslaunch_add_file_check(${file} ${options}
      DEPENDENCIES camera_node stereo_node mapper_node sim_run_monitor soak_monitor
      hdr_stereo_nodelets)
  endforeach()
endif()
