# cb_perception_flatness: global flatness (normal-histogram entropy), local flatness (largest
# wrinkle's score), coverage, and their calibration file (thesis 3.7.2).
add_library(cb_perception_flatness
  flatness.cpp
)
target_link_libraries(cb_perception_flatness PUBLIC cb_cell cb_perception_baseline opencv_core
                      opencv_imgproc)
cb_warnings(cb_perception_flatness)
