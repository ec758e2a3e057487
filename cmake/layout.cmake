# The package's layout rules (scripts/check_layout): which module may include
# which. The gtest runs the check on this tree and on trees that break it.
hdr_stereo_add_gtest(test_check_layout test/test_check_layout.cpp)
# One table of parameter ranges: the core's tables against cfg/*.cfg.
hdr_stereo_add_gtest(test_parameter_ranges test/test_parameter_ranges.cpp)
