# common: value types every module shares (the stereo camera model, a run's
# frame accounting).
target_sources(hdr_stereo_core PRIVATE
  src/common/stereo_camera_model.cpp
  src/common/frame_accounting.cpp
  src/common/atomic_file.cpp
  src/common/drop_log.cpp
  src/common/regular_file.cpp
  src/common/image_header.cpp
  src/common/save_directory.cpp)

hdr_stereo_add_gtest(test_stereo_camera_model test/test_stereo_camera_model.cpp)
hdr_stereo_add_gtest(test_common_reliability test/test_common_reliability.cpp)
hdr_stereo_add_gtest(test_common_enum_names test/test_common_enum_names.cpp)
