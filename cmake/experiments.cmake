# experiments: tools that reproduce the paper's experiments on the simulator
# with the core library alone (no ROS master), writing tables and PNG figures.
add_library(hdr_stereo_experiment_rig STATIC tools/experiment_rig.cpp)
hdr_stereo_configure(hdr_stereo_experiment_rig)
target_link_libraries(hdr_stereo_experiment_rig hdr_stereo_core)

hdr_stereo_add_tool(corner_experiment tools/corner_experiment.cpp hdr_stereo_experiment_rig)

# The main job's end: saves the map, draws it from above, compares it with the
# simulator's ground truth and stops the run (launch/hdr_stereo_sim.launch).
hdr_stereo_add_node(sim_run_monitor src/nodes/sim_run_monitor.cpp)
# scripts/soak's measuring node (launch/soak.launch).
hdr_stereo_add_node(soak_monitor src/nodes/soak_monitor.cpp)

hdr_stereo_add_tool(drive_experiment tools/drive_experiment.cpp hdr_stereo_experiment_rig)

# scripts/run_demo's last step: the runs side by side (table and top views).
hdr_stereo_add_tool(demo_report tools/demo_report.cpp)
