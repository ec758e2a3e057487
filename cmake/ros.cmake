# ros: the adapter library between ROS messages and core types, used by all nodes.
target_sources(hdr_stereo_ros PRIVATE
  src/ros/parameters.cpp
  src/ros/frame_memory.cpp
  src/ros/camera_info_conversion.cpp)
