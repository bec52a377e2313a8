# The cloth mask from depth alone (perception/segment/), on synthetic table-and-box maps.
cb_add_test(perception_segment_test table_mask_test.cpp)
target_link_libraries(perception_segment_test PRIVATE cb_perception_segment opencv_imgcodecs)
