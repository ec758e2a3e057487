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

# The shipped launch files started as a user starts them: vehicle.launch on the
# sim backend, and camera.launch + stereo.launch + mapper.launch together.
hdr_stereo_add_rostest(test/vehicle_launch.test
  DEPENDENCIES hdr_stereo_nodelets)
hdr_stereo_add_rostest(test/launch_files_together.test
  DEPENDENCIES camera_node stereo_node mapper_node)
# doc/vehicle.md's recipes as typed: the nodelet recipe beside image_proc, and
# the vehicle / base station split as two roslaunch processes on two loopback
# addresses.
hdr_stereo_add_rostest(test/nodelet_recipe.test
  DEPENDENCIES hdr_stereo_nodelets)
hdr_stereo_add_rostest(test/two_machines.test
  DEPENDENCIES hdr_stereo_nodelets mapper_node)
# Clean runs of hdr_stereo_sim.launch (to its end), replay.launch (on that
# run's bag, to its end) and vehicle.launch (sim) log nothing at WARN or above.
hdr_stereo_add_rostest(test/quiet_runs.test
  DEPENDENCIES hdr_stereo_nodelets sim_run_monitor)
