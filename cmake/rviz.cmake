# The shipped rviz config (config/hdr_stereo.rviz) with real rviz on Xvfb, on
# the simulated pipeline. Needs the rviz, xvfb and imagemagick Debian packages.
hdr_stereo_add_rostest_gtest(test_rviz_config test/rviz_config.test test/test_rviz_config.cpp)
if(TARGET test_rviz_config)
  add_dependencies(test_rviz_config camera_node stereo_node mapper_node)
endif()
