# mapping: binning into hit voxels, ray tracing into a log-odds OctoMap, map
# statistics and files; mapper_node.
target_sources(hdr_stereo_core PRIVATE
  src/mapping/point_cloud.cpp
  src/mapping/mapper_params.cpp
  src/mapping/depth_sensor_model.cpp
  src/mapping/hit_voxel_binning.cpp
  src/mapping/voxel_key_set.cpp
  src/mapping/cloud_integrator.cpp
  src/mapping/tree_update.cpp
  src/mapping/occupied_voxels.cpp
  src/mapping/projected_map.cpp
  src/mapping/map_statistics.cpp
  src/mapping/map_file.cpp
  src/mapping/occupancy_map.cpp)

hdr_stereo_add_gtest(test_mapping_voxel_ray test/test_mapping_voxel_ray.cpp)
hdr_stereo_add_gtest(test_mapping_integrator test/test_mapping_integrator.cpp)
hdr_stereo_add_gtest(test_mapping_map test/test_mapping_map.cpp)
hdr_stereo_add_gtest(test_mapping_depth_sensor_model test/test_mapping_depth_sensor_model.cpp)

hdr_stereo_add_benchmark(bench_mapper bench/bench_mapper.cpp)
if(TARGET bench_mapper)
  target_compile_definitions(bench_mapper PRIVATE
    HDR_STEREO_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()

target_sources(hdr_stereo_ros PRIVATE
  src/ros/point_cloud_conversion.cpp
  src/ros/map_conversion.cpp)
target_sources(hdr_stereo_nodes PRIVATE
  src/nodes/mapper/mapper.cpp
  src/nodes/mapper/mapper_node_params.cpp
  src/nodes/mapper/octomap_server_params.cpp)
target_sources(hdr_stereo_nodelets PRIVATE src/nodes/mapper/mapper_nodelet.cpp)
hdr_stereo_add_node(mapper_node src/nodes/mapper_node.cpp)
target_link_libraries(mapper_node hdr_stereo_nodes)
# octomap_msgs (octomap_binary / octomap_full topics and services, as
# octomap_server): optional. Noetic has it; Debian 12 does not package it.
find_package(octomap_msgs QUIET)
if(octomap_msgs_FOUND)
  message(STATUS "hdr_stereo: octomap_msgs found: mapper_node serves octomap_binary / octomap_full")
  # PUBLIC: mapper.h declares the octomap_msgs members, so every user of it
  # (node, nodelet, tests) must see the same definition.
  target_compile_definitions(hdr_stereo_nodes PUBLIC HDR_STEREO_HAVE_OCTOMAP_MSGS)
  target_include_directories(hdr_stereo_nodes SYSTEM PUBLIC ${octomap_msgs_INCLUDE_DIRS})
else()
  message(STATUS "hdr_stereo: octomap_msgs not found: mapper_node without octomap_binary / octomap_full")
endif()
hdr_stereo_add_rostest_gtest(test_mapper_node test/mapper_node_tf.test test/test_mapper_node.cpp)
if(TARGET test_mapper_node)
  add_dependencies(test_mapper_node mapper_node)
  # The test starts the node itself once, with a bad parameter.
  target_compile_definitions(test_mapper_node PRIVATE
    HDR_STEREO_MAPPER_NODE="$<TARGET_FILE:mapper_node>")
endif()
hdr_stereo_add_gtest(test_mapping_ros_conversion test/test_mapping_ros_conversion.cpp)
if(TARGET test_mapping_ros_conversion)
  target_link_libraries(test_mapping_ros_conversion hdr_stereo_ros)
endif()

# The map seen from above (the main job's and the experiments' picture).
target_sources(hdr_stereo_core PRIVATE src/mapping/top_view.cpp)
