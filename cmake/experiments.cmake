# experiments: tools that reproduce the paper's experiments on the simulator
# with the core and evaluation libraries alone (no ROS master), writing tables
# and PNG figures.
hdr_stereo_add_tool(corner_experiment tools/corner_experiment.cpp hdr_stereo_eval)

# The main job's end: saves the map, draws it from above, compares it with the
# simulator's ground truth and stops the run (launch/hdr_stereo_sim.launch).
hdr_stereo_add_node(sim_run_monitor src/nodes/sim_run_monitor.cpp)
target_link_libraries(sim_run_monitor hdr_stereo_eval)
# scripts/soak's measuring node (launch/soak.launch), and the same as a nodelet
# in the pipeline's manager (config/soak_monitor_nodelet.xml), where the clouds
# reach it as pointers.
hdr_stereo_add_node(soak_monitor src/nodes/soak_monitor.cpp)
add_library(hdr_stereo_soak_monitor SHARED src/nodes/soak/soak_monitor_nodelet.cpp)
hdr_stereo_configure(hdr_stereo_soak_monitor)
target_link_libraries(hdr_stereo_soak_monitor hdr_stereo_ros)
install(TARGETS hdr_stereo_soak_monitor
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

hdr_stereo_add_tool(drive_experiment tools/drive_experiment.cpp hdr_stereo_eval)

# scripts/run_demo's last step: the runs side by side (table and top views).
hdr_stereo_add_tool(demo_report tools/demo_report.cpp hdr_stereo_eval)

# The HDR routes (best single, auto, Mertens fusion, bracket, adaptive) on a
# relit Middlebury-layout folder, against its ground truth.
hdr_stereo_add_tool(bracket_eval tools/bracket_eval.cpp hdr_stereo_eval)
hdr_stereo_add_gtest(test_bracket_eval test/test_bracket_eval.cpp)
if(TARGET test_bracket_eval)
  add_dependencies(test_bracket_eval bracket_eval)
  target_compile_definitions(test_bracket_eval PRIVATE
    HDR_STEREO_BRACKET_EVAL="$<TARGET_FILE:bracket_eval>")
endif()

# Why a pair with its eyes exposed apart is dropped, not compensated
# (doc/exposure.md, "Exposure transitions").
hdr_stereo_add_tool(eyes_apart_study tools/eyes_apart_study.cpp hdr_stereo_eval)

# Data of the paper's Fig. 2, 3 and 4 (tools/plot_figures draws them).
hdr_stereo_add_tool(paper_figures tools/paper_figures.cpp hdr_stereo_eval)
target_compile_definitions(paper_figures PRIVATE HDR_STEREO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# drive_experiment's range bands and tools/compare_techniques (the protocol
# for "A is at least as good as B" on the drives) on one small run, two draws.
hdr_stereo_add_gtest(test_compare_techniques test/test_compare_techniques.cpp)
if(TARGET test_compare_techniques)
  add_dependencies(test_compare_techniques drive_experiment)
  target_compile_definitions(test_compare_techniques PRIVATE
    HDR_STEREO_DRIVE_EXPERIMENT="$<TARGET_FILE:drive_experiment>")
endif()

# The experiment tools refuse a bad command line before any work (no result
# folder made).
hdr_stereo_add_gtest(test_experiment_command_lines test/test_experiment_command_lines.cpp)
if(TARGET test_experiment_command_lines)
  add_dependencies(test_experiment_command_lines drive_experiment corner_experiment sim_snapshot
    sim_doc_images)
  target_compile_definitions(test_experiment_command_lines PRIVATE
    HDR_STEREO_DRIVE_EXPERIMENT="$<TARGET_FILE:drive_experiment>"
    HDR_STEREO_CORNER_EXPERIMENT="$<TARGET_FILE:corner_experiment>"
    HDR_STEREO_SIM_SNAPSHOT="$<TARGET_FILE:sim_snapshot>"
    HDR_STEREO_SIM_DOC_IMAGES="$<TARGET_FILE:sim_doc_images>")
endif()

# A diagnostic of the mapper's depth sensor model (doc/results/sensor_model):
# the truth-free disparity noise estimate against the simulator's true error.
# Not installed: it is no part of the product.
add_executable(disparity_sigma_study tools/disparity_sigma_study.cpp)
hdr_stereo_configure(disparity_sigma_study)
target_link_libraries(disparity_sigma_study hdr_stereo_eval)
