# cb_perception_segment: the cloth mask from depth alone (table plane + height threshold),
# for frames without a simulator mask (docs/sensors.md).
add_library(cb_perception_segment table_mask.cpp)
target_include_directories(cb_perception_segment PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_perception_segment PUBLIC cb_cell opencv_core opencv_imgproc Eigen3::Eigen)
cb_warnings(cb_perception_segment)
