# exposure: the exposure space, cycle patterns, the limit prober and the
# scheduler that interleaves cycling and probing (all ROS-free).
target_sources(hdr_stereo_core PRIVATE
  src/exposure/exposure_space.cpp
  src/exposure/cycle_pattern.cpp
  src/exposure/limit_prober.cpp
  src/exposure/coverage_prober.cpp
  src/exposure/grey_world_controller.cpp
  src/exposure/metering.cpp
  src/exposure/scheduler_config.cpp
  src/exposure/exposure_scheduler.cpp
  src/exposure/scheduler_probe.cpp
  src/exposure/exposure_transition.cpp
  src/exposure/eye_level_check.cpp)

hdr_stereo_add_gtest(test_exposure_space test/test_exposure_space.cpp)
hdr_stereo_add_gtest(test_exposure_cycle_pattern test/test_exposure_cycle_pattern.cpp)
hdr_stereo_add_gtest(test_exposure_limit_prober test/test_exposure_limit_prober.cpp)
hdr_stereo_add_gtest(test_exposure_scheduler test/test_exposure_scheduler.cpp)
hdr_stereo_add_gtest(test_exposure_sim_loop test/test_exposure_sim_loop.cpp)
hdr_stereo_add_gtest(test_exposure_coverage_prober test/test_exposure_coverage_prober.cpp)
hdr_stereo_add_gtest(test_exposure_metering test/test_exposure_metering.cpp)
# The probe across camera faults (frames missing, commands not taken).
hdr_stereo_add_gtest(test_exposure_probe_gaps test/test_exposure_probe_gaps.cpp)
