# Every launch file checked by roslaunch-check in the test run (syntax,
# includes, declared dependencies, node executables present).
if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  file(GLOB HDR_STEREO_LAUNCH_FILES RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/launch/*.launch)
  foreach(file ${HDR_STEREO_LAUNCH_FILES})
    set(options "")
    # replay.launch's bag:= has no default: the user names the bag.
    if(file STREQUAL "launch/replay.launch")
      set(options IGNORE_UNSET_ARGS)
    endif()
    roslaunch_add_file_check(${file} ${options}
      DEPENDENCIES camera_node stereo_node mapper_node sim_run_monitor soak_monitor
      hdr_stereo_nodelets)
  endforeach()
endif()
