# The ROS-free core that a robot's AArch64 board (Jetson and the like) runs
# beside ROS, and its gtests, cross-built with Debian's AArch64 toolchain for
# scripts/check_aarch64, which runs the tests under qemu-user. Not the whole
# package: Debian 12 packages neither ROS 1 nor every dependency co-installable
# for arm64 beside amd64 (see scripts/check_aarch64 for what is left out).
#   cmake -S test/cross -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=test/cross/aarch64-linux-gnu.cmake
#     -DHDR_STEREO_TEST_DATA=DIR
cmake_minimum_required(VERSION 3.16)
project(hdr_stereo_aarch64 CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
get_filename_component(repo "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(HDR_STEREO_TEST_DATA "" CACHE PATH "the shared test data, its PNGs as PGM (scripts/check_aarch64)")

# The :arm64 libraries by name: Debian's arm64 libopencv-dev (OpenCVConfig.cmake)
# and liboctomap-dev are not co-installable with the amd64 ones, their
# arch-independent headers are the host's.
set(arch_lib /usr/lib/aarch64-linux-gnu)
set(opencv_libs ${arch_lib}/libopencv_core.so.406 ${arch_lib}/libopencv_imgproc.so.406
  ${arch_lib}/libopencv_calib3d.so.406)
set(octomap_libs ${arch_lib}/liboctomap.so.1.9 ${arch_lib}/liboctomath.so.1.9)
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)

# The core modules that need no imgcodecs, libdc1394 or yaml-cpp headers of
# their own: common, exposure, mapping (but the map picture), stereo (but the
# quality tables, which read ground-truth PNGs).
file(GLOB core_sources
  ${repo}/src/common/*.cpp ${repo}/src/exposure/*.cpp ${repo}/src/mapping/*.cpp
  ${repo}/src/stereo/*.cpp)
list(REMOVE_ITEM core_sources ${repo}/src/stereo/disparity_quality.cpp
  ${repo}/src/mapping/top_view.cpp)
add_library(hdr_stereo_core_aarch64 SHARED ${core_sources})
target_include_directories(hdr_stereo_core_aarch64 PUBLIC ${repo}/include)
target_include_directories(hdr_stereo_core_aarch64 SYSTEM PUBLIC /usr/include/opencv4
  /usr/include/aarch64-linux-gnu/opencv4 /usr/include/eigen3)
target_link_libraries(hdr_stereo_core_aarch64 PUBLIC ${opencv_libs} ${octomap_libs})
# -ffp-contract=off: unfused floating point, as cmake/hdr_stereo_targets.cmake
# sets for AArch64 (the mapper equals OctoMap's insertPointCloud bit for bit).
target_compile_options(hdr_stereo_core_aarch64 PRIVATE -Wall -Wextra -Werror -ffp-contract=off)
# As cmake/stereo.cmake: the matcher's loops at -O3.
set_source_files_properties(${repo}/src/stereo/sad_kernel.cpp ${repo}/src/stereo/prefilter.cpp
  ${repo}/src/stereo/speckle_filter.cpp ${repo}/src/stereo/block_matcher.cpp
  PROPERTIES COMPILE_OPTIONS "-O3")

enable_testing()
set(tests
  test_stereo_sad_kernel test_stereo_matcher test_stereo_speckle_filter test_stereo_merge
  test_stereo_disparity_noise test_stereo_camera_model
  test_exposure_space test_exposure_cycle_pattern test_exposure_limit_prober
  test_exposure_scheduler test_exposure_probe_gaps
  test_mapping_voxel_ray test_mapping_integrator test_mapping_depth_sensor_model)
foreach(name ${tests})
  add_executable(${name} ${repo}/test/${name}.cpp)
  target_link_libraries(${name} hdr_stereo_core_aarch64 GTest::gtest GTest::gtest_main
    Threads::Threads)
  target_compile_options(${name} PRIVATE -O1 -Wall -Wextra -Werror -ffp-contract=off)
  target_compile_definitions(${name} PRIVATE HDR_STEREO_TEST_PGM_IMAGES
    HDR_STEREO_SOURCE_DIR="${repo}" HDR_STEREO_DATA_DIR="${HDR_STEREO_TEST_DATA}")
  add_test(NAME ${name} COMMAND ${name})
endforeach()
