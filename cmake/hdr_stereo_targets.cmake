# Helpers every module file uses, so that warnings, include paths and test
# registration are decided in one place.

set(HDR_STEREO_WARNING_FLAGS -Wall -Wextra)
if(HDR_STEREO_WERROR)
  list(APPEND HDR_STEREO_WARNING_FLAGS -Werror)
endif()

# Floating point as on x86-64, whose baseline has no FMA: on AArch64 GCC fuses
# a * b + c by default, which moves the mapper's ray traversal off OctoMap's
# in the last bit (test_mapping_integrator's exact log-odds equality failed so
# under qemu). test/cross/CMakeLists.txt sets the same for its cross build.
set(HDR_STEREO_ARCH_FLAGS "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(HDR_STEREO_ARCH_FLAGS -ffp-contract=off)
endif()

# Dependencies' headers are SYSTEM so that their warnings are not ours.
set(HDR_STEREO_SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OCTOMAP_INCLUDE_DIRS}
  ${YAML_CPP_INCLUDE_DIR} ${DC1394_INCLUDE_DIRS})

function(hdr_stereo_configure target)
  target_compile_options(${target} PRIVATE ${HDR_STEREO_WARNING_FLAGS} ${HDR_STEREO_ARCH_FLAGS})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_include_directories(${target} SYSTEM PUBLIC ${HDR_STEREO_SYSTEM_INCLUDES})
endfunction()

# The ROS-free core library; modules add sources with target_sources.
function(hdr_stereo_add_core_library)
  add_library(hdr_stereo_core SHARED "")
  hdr_stereo_configure(hdr_stereo_core)
  target_link_libraries(hdr_stereo_core PUBLIC ${OpenCV_LIBRARIES} ${OCTOMAP_LIBRARIES}
    ${YAML_CPP_LIBRARIES} ${DC1394_LIBRARIES} ${CMAKE_DL_LIBS})
  install(TARGETS hdr_stereo_core
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# The evaluation (ground-truth comparison, run summaries, the experiment rig
# and the experiment tools' command line): the lab beside the product. It
# links the core; the core never includes it (scripts/check_layout).
function(hdr_stereo_add_eval_library)
  add_library(hdr_stereo_eval SHARED "")
  hdr_stereo_configure(hdr_stereo_eval)
  target_link_libraries(hdr_stereo_eval PUBLIC hdr_stereo_core)
  install(TARGETS hdr_stereo_eval
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# Conversions between ROS messages and core types, shared by the nodes.
function(hdr_stereo_add_ros_library)
  add_library(hdr_stereo_ros SHARED "")
  hdr_stereo_configure(hdr_stereo_ros)
  target_include_directories(hdr_stereo_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
  target_link_libraries(hdr_stereo_ros PUBLIC hdr_stereo_core ${catkin_LIBRARIES})
  add_dependencies(hdr_stereo_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
  install(TARGETS hdr_stereo_ros
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# The nodes' classes (camera driver, stereo, mapper), shared by the node
# executables and the nodelets; modules add sources with target_sources.
function(hdr_stereo_add_node_library)
  add_library(hdr_stereo_nodes SHARED "")
  hdr_stereo_configure(hdr_stereo_nodes)
  target_link_libraries(hdr_stereo_nodes PUBLIC hdr_stereo_ros)
  install(TARGETS hdr_stereo_nodes
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# The nodelets of nodelet_plugins.xml (installed by CMakeLists.txt), one thin wrapper per node class. Kept
# apart from hdr_stereo_nodes so that the node executables do not carry
# pluginlib registrations.
function(hdr_stereo_add_nodelet_library)
  add_library(hdr_stereo_nodelets SHARED "")
  hdr_stereo_configure(hdr_stereo_nodelets)
  target_link_libraries(hdr_stereo_nodelets hdr_stereo_nodes)
  install(TARGETS hdr_stereo_nodelets
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()

# A ROS node: the only kind of target that sees catkin's (ROS) include paths.
function(hdr_stereo_add_node name)
  add_executable(${name} ${ARGN})
  hdr_stereo_configure(${name})
  target_link_libraries(${name} hdr_stereo_ros)
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# A command-line tool on the core (experiments, quality tables, doc images),
# built by `all` and installed (rosrun hdr_stereo <tool> in an install space); it links hdr_stereo_core unless other libraries are named.
function(hdr_stereo_add_tool name source)
  add_executable(${name} ${source})
  hdr_stereo_configure(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  if(ARGN)
    target_link_libraries(${name} ${ARGN})
  else()
    target_link_libraries(${name} hdr_stereo_core)
  endif()
endfunction()

# Test code is built at -O1 (the code under test keeps the build type's -O3
# in its libraries): the test files are two fifths of the cold build's
# compiler time, most of it gtest's and the ROS messages' templates, and -O1
# compiles them a fifth faster than -O3 (GCC takes the last -O given).
function(hdr_stereo_configure_test target)
  hdr_stereo_configure(${target})
  target_compile_options(${target} PRIVATE -O1)
endfunction()

# A gtest of the core: no ROS master, no ROS includes needed.
function(hdr_stereo_add_gtest name)
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${ARGN} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    if(TARGET ${name})
      hdr_stereo_configure_test(${name})
      target_link_libraries(${name} hdr_stereo_core ${GTEST_MAIN_LIBRARIES})
      target_compile_definitions(${name} PRIVATE
        HDR_STEREO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        HDR_STEREO_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
      set_property(GLOBAL APPEND PROPERTY HDR_STEREO_GTESTS ${name})
    endif()
  endif()
endfunction()

# `gtests`: every gtest above (those without a ROS master), for the sanitizer
# run, which builds and runs exactly these (run_tests_hdr_stereo_gtest).
function(hdr_stereo_add_gtests_target)
  get_property(gtests GLOBAL PROPERTY HDR_STEREO_GTESTS)
  if(gtests)
    add_custom_target(gtests DEPENDS ${gtests})
  endif()
endfunction()

# A rostest launch file; DEPENDENCIES names the nodes (and test nodes) it starts.
function(hdr_stereo_add_rostest file)
  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    add_rostest(${file} ${ARGN})
  endif()
endfunction()

# Executable of a rostest-gtest (registered by add_rostest_gtest with its launch file).
function(hdr_stereo_add_rostest_gtest name launch_file)
  if(CATKIN_ENABLE_TESTING)
    find_package(rostest REQUIRED)
    add_rostest_gtest(${name} ${launch_file} ${ARGN})
    if(TARGET ${name})
      hdr_stereo_configure_test(${name})
      target_link_libraries(${name} hdr_stereo_ros)
    endif()
  endif()
endfunction()

# A Google Benchmark binary, built with `all` when libbenchmark is present.
function(hdr_stereo_add_benchmark name)
  if(benchmark_FOUND)
    add_executable(${name} ${ARGN})
    hdr_stereo_configure(${name})
    target_link_libraries(${name} hdr_stereo_core benchmark::benchmark)
  endif()
endfunction()
