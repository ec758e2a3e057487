# sim: see DESIGN.md. Add core sources with target_sources(hdr_stereo_core ...),
# the node with hdr_stereo_add_node, tests with hdr_stereo_add_gtest / _rostest.
