# sim: the simulated HDR stereo camera (scenes, lighting, sensor model,
# trajectories, ground truth) and the simulator backend of the camera interface.
target_sources(hdr_stereo_core PRIVATE
  src/sim/trajectory.cpp
  src/sim/scene_file.cpp
  src/sim/scene_memory.cpp
  src/sim/surface_texture.cpp
  src/sim/rasterizer.cpp
  src/sim/light_maps.cpp
  src/sim/scene_renderer.cpp
  src/sim/sensor_model.cpp
  src/sim/visible_surfaces.cpp
  src/sim/image_scene.cpp
  src/sim/lens_glare.cpp
  src/sim/indirect_light.cpp
  src/sim/odometry_noise.cpp
  src/camera/sim_stereo_camera.cpp
  src/camera/sim_camera_preset.cpp)
set_property(SOURCE src/sim/scene_file.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  HDR_STEREO_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")

# The longest gtests first (CMakeLists.txt: the order tests start in).
hdr_stereo_add_gtest(test_sim_preset_effects test/test_sim_preset_effects.cpp)
hdr_stereo_add_gtest(test_sim_presets test/test_sim_presets.cpp)
hdr_stereo_add_gtest(test_sim_camera test/test_sim_camera.cpp)

# Tools: snapshots of scenes.
hdr_stereo_add_tool(sim_snapshot tools/sim_snapshot.cpp)
hdr_stereo_add_benchmark(bench_sim bench/bench_sim.cpp)
hdr_stereo_add_gtest(test_sim_sensor test/test_sim_sensor.cpp)
hdr_stereo_add_gtest(test_sim_dynamic_range test/test_sim_dynamic_range.cpp)
hdr_stereo_add_gtest(test_sim_geometry test/test_sim_geometry.cpp)
hdr_stereo_add_tool(sim_doc_images tools/sim_doc_images.cpp)
hdr_stereo_add_gtest(test_sim_scene_file test/test_sim_scene_file.cpp)
hdr_stereo_add_gtest(test_sim_trajectory test/test_sim_trajectory.cpp)
hdr_stereo_add_gtest(test_sim_visible_surfaces test/test_sim_visible_surfaces.cpp)
hdr_stereo_add_gtest(test_sim_image_scene test/test_sim_image_scene.cpp)
hdr_stereo_add_gtest(test_sim_lighting test/test_sim_lighting.cpp)
hdr_stereo_add_gtest(test_sim_realism test/test_sim_realism.cpp)
hdr_stereo_add_gtest(test_sim_indirect_light test/test_sim_indirect_light.cpp)
hdr_stereo_add_gtest(test_sim_flicker test/test_sim_flicker.cpp)
hdr_stereo_add_gtest(test_sim_gloss test/test_sim_gloss.cpp)
hdr_stereo_add_tool(sim_texture_stats tools/sim_texture_stats.cpp hdr_stereo_eval)
