# ros: the adapter library between ROS messages and core types, used by all nodes.
target_sources(hdr_stereo_ros PRIVATE
  src/ros/parameters.cpp
  src/ros/camera_info_conversion.cpp
  src/ros/exposure_feedback.cpp)
