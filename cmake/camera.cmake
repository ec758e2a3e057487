# camera: the stereo camera interface, its backends (sim, dc1394) and camera_node.
hdr_stereo_add_node(camera_node src/nodes/camera_node.cpp)

hdr_stereo_add_rostest_gtest(test_camera_info_contents test/camera_node_camera_info.test
  test/test_camera_info_contents.cpp)
