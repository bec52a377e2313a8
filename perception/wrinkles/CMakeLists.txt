# cb_perception_wrinkles: ridge tracking, grouping, splitting, curve fit, triplets, wrinkle
# measures and grasp candidates (thesis 3.5, 4.4.4-4.5.1). Reads SurfaceMaps only (its header),
# so it does not link the surface stages.
add_library(cb_perception_wrinkles
  curve_fit.cpp
  grasp.cpp
  ridge_tracking.cpp
  wrinkles.cpp
)
target_include_directories(cb_perception_wrinkles PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_perception_wrinkles PUBLIC cb_cell Eigen3::Eigen opencv_core
                      PRIVATE opencv_imgproc)
cb_warnings(cb_perception_wrinkles)
