# stereo: SAD block matching with texture confidence, the static merge, per-frame
# statistics and reprojection (core); stereo_node; tests, benchmark, quality tool.
target_sources(hdr_stereo_core PRIVATE
  src/stereo/block_matcher.cpp
  src/stereo/prefilter.cpp
  src/stereo/sad_kernel.cpp
  src/stereo/disparity_merge.cpp
  src/stereo/disparity_statistics.cpp
  src/stereo/reprojection.cpp)
# The matcher's inner loops: -O3 lets the compiler unroll and vectorise them
# (still baseline SSE2 on x86-64, no -march).
set_source_files_properties(src/stereo/sad_kernel.cpp src/stereo/prefilter.cpp
  PROPERTIES COMPILE_OPTIONS "-O3")

hdr_stereo_add_gtest(test_stereo_matcher test/test_stereo_matcher.cpp)
hdr_stereo_add_gtest(test_stereo_merge test/test_stereo_merge.cpp)
