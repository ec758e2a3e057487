# eval: the evaluation beside the product. Ground-truth comparison of a map,
# the summary of a run on the simulator (sim_run_monitor writes it,
# demo_report reads it), the experiments' rig and their command line. The
# core modules never include it (scripts/check_layout fails on such an include).
target_sources(hdr_stereo_eval PRIVATE
  src/eval/ground_truth_comparison.cpp
  src/eval/run_summary.cpp
  src/eval/experiment_rig.cpp
  src/eval/experiment_cli.cpp)

hdr_stereo_add_gtest(test_eval_ground_truth test/test_eval_ground_truth.cpp)
hdr_stereo_add_gtest(test_eval_run_summary test/test_eval_run_summary.cpp)
hdr_stereo_add_gtest(test_eval_experiment_rig test/test_eval_experiment_rig.cpp)
# Frames mid-transition on the simulator (through the experiments' rig, as
# camera_node labels them): never merged or probed under a wrong tag.
hdr_stereo_add_gtest(test_exposure_transition test/test_exposure_transition.cpp)
foreach(test test_eval_ground_truth test_eval_run_summary test_eval_experiment_rig
    test_exposure_transition)
  if(TARGET ${test})
    target_link_libraries(${test} hdr_stereo_eval)
  endif()
endforeach()
