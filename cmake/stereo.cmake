# stereo: SAD block matching with texture confidence, the static merge, per-frame
# statistics and reprojection (core); stereo_node; tests, benchmark, quality tool.
target_sources(hdr_stereo_core PRIVATE
  src/stereo/block_matcher.cpp
  src/stereo/prefilter.cpp
  src/stereo/sad_kernel.cpp
  src/stereo/speckle_filter.cpp
  src/stereo/narrow_run_filter.cpp
  src/stereo/disparity_merge.cpp
  src/stereo/valid_mask.cpp
  src/stereo/disparity_statistics.cpp
  src/stereo/reprojection.cpp
  src/stereo/rectification.cpp
  src/stereo/disparity_quality.cpp
  src/stereo/disparity_noise.cpp)
# The matcher's inner loops: -O3 lets the compiler unroll and vectorise them
# (still baseline SSE2 on x86-64, no -march; the AVX2 and AVX-512BW paths of
# sad_kernel.cpp are compiled per function and chosen at run time).
set_source_files_properties(src/stereo/sad_kernel.cpp src/stereo/prefilter.cpp
  src/stereo/speckle_filter.cpp src/stereo/block_matcher.cpp
  PROPERTIES COMPILE_OPTIONS "-O3")

target_sources(hdr_stereo_ros PRIVATE
  src/ros/stereo_conversion.cpp
  src/ros/stereo_config.cpp)

target_sources(hdr_stereo_nodes PRIVATE
  src/nodes/stereo/stereo.cpp
  src/nodes/stereo/stereo_node_params.cpp
  src/nodes/stereo/stereo_pair_input.cpp
  src/nodes/stereo/stereo_output.cpp
  src/nodes/stereo/stereo_diagnostics.cpp
  src/nodes/stereo/frame_drops.cpp
  src/nodes/stereo/exposure_memory.cpp)
target_sources(hdr_stereo_nodelets PRIVATE src/nodes/stereo/stereo_nodelet.cpp)
hdr_stereo_add_node(stereo_node src/nodes/stereo_node.cpp)
target_link_libraries(stereo_node hdr_stereo_nodes)

hdr_stereo_add_gtest(test_stereo_matcher test/test_stereo_matcher.cpp)
hdr_stereo_add_gtest(test_stereo_sad_kernel test/test_stereo_sad_kernel.cpp)
hdr_stereo_add_gtest(test_stereo_speckle_filter test/test_stereo_speckle_filter.cpp)
hdr_stereo_add_gtest(test_stereo_narrow_run_filter test/test_stereo_narrow_run_filter.cpp)
hdr_stereo_add_gtest(test_stereo_merge test/test_stereo_merge.cpp)
hdr_stereo_add_gtest(test_stereo_quality test/test_stereo_quality.cpp)
# ... and the tool's command line, checked whole before any matching.
if(TARGET test_stereo_quality)
  add_dependencies(test_stereo_quality stereo_quality)
  target_compile_definitions(test_stereo_quality PRIVATE
    HDR_STEREO_STEREO_QUALITY="$<TARGET_FILE:stereo_quality>")
endif()
hdr_stereo_add_gtest(test_stereo_disparity_noise test/test_stereo_disparity_noise.cpp)
hdr_stereo_add_gtest(test_stereo_rectification test/test_stereo_rectification.cpp)
# Message conversions: a gtest without master, so it links the ROS adapter library.
hdr_stereo_add_gtest(test_stereo_conversion test/test_stereo_conversion.cpp)
if(TARGET test_stereo_conversion)
  target_link_libraries(test_stereo_conversion hdr_stereo_ros)
endif()

hdr_stereo_add_benchmark(bench_stereo bench/bench_stereo.cpp)
if(TARGET bench_stereo)
  target_compile_definitions(bench_stereo PRIVATE
    HDR_STEREO_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()

hdr_stereo_add_rostest_gtest(test_stereo_node_pipeline test/stereo_node_pipeline.test
  test/test_stereo_node_pipeline.cpp)

# The quality table against StereoBM on the Middlebury scenes (built by `all`).
hdr_stereo_add_tool(stereo_quality tools/stereo_quality.cpp hdr_stereo_eval)
target_compile_definitions(stereo_quality PRIVATE
  HDR_STEREO_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
set_target_properties(stereo_quality PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
hdr_stereo_add_rostest(test/stereo_node_rectify.test
  DEPENDENCIES stereo_node test_stereo_node_pipeline)

# Interop with Debian's stereo_image_proc: it rectifies our camera's
# raw images for our stereo_node, and both match the same frames.
hdr_stereo_add_rostest_gtest(test_interop_stereo_image_proc test/interop_stereo_image_proc.test
  test/test_interop_stereo_image_proc.cpp)
if(TARGET test_interop_stereo_image_proc)
  add_dependencies(test_interop_stereo_image_proc stereo_node camera_node)
endif()
# The stereo nodelet in one manager with image_proc's rectify nodelets (as
# stereo_image_proc.launch loads them) on camera_node's raw images.
hdr_stereo_add_rostest(test/stereo_nodelet_manager.test
  DEPENDENCIES camera_node hdr_stereo_nodelets)
