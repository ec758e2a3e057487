# Fuzzing (-DHDR_STEREO_FUZZ=ON, clang): libFuzzer targets for every parser of
# outside input: scene files, map files and their headers, texture images,
# Image -> matcher input, PointCloud2 -> points, camera_info -> calibration and
# rectification. Seeds in
# test/fuzz/corpus/<target>; scripts/run_tests --sanitize runs each briefly,
# doc/reliability.md says how to run them longer. They land in <build>/fuzz.
function(hdr_stereo_add_fuzzer name source)
  add_executable(${name} ${source})
  hdr_stereo_configure(${name})
  target_link_libraries(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES LINK_FLAGS "-fsanitize=fuzzer"
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  set_property(GLOBAL APPEND PROPERTY HDR_STEREO_FUZZERS ${name})
endfunction()

if(HDR_STEREO_FUZZ)
  hdr_stereo_add_fuzzer(fuzz_scene_file test/fuzz/fuzz_scene_file.cpp hdr_stereo_core)
  hdr_stereo_add_fuzzer(fuzz_map_file test/fuzz/fuzz_map_file.cpp hdr_stereo_core)
  hdr_stereo_add_fuzzer(fuzz_map_header test/fuzz/fuzz_map_header.cpp hdr_stereo_core)
  hdr_stereo_add_fuzzer(fuzz_texture_image test/fuzz/fuzz_texture_image.cpp hdr_stereo_core)
  hdr_stereo_add_fuzzer(fuzz_image_conversion test/fuzz/fuzz_image_conversion.cpp hdr_stereo_ros)
  hdr_stereo_add_fuzzer(fuzz_point_cloud2 test/fuzz/fuzz_point_cloud2.cpp hdr_stereo_ros)
  hdr_stereo_add_fuzzer(fuzz_camera_info test/fuzz/fuzz_camera_info.cpp hdr_stereo_ros)
  get_property(fuzzers GLOBAL PROPERTY HDR_STEREO_FUZZERS)
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()
