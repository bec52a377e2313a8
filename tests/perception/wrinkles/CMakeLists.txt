# Unit tests of the wrinkle stages on drawn maps and on analytic surface maps (no surface stage).
cb_add_test(wrinkles_test
  ridge_tracking_test.cpp
  curve_fit_test.cpp
  wrinkles_test.cpp
  grasp_test.cpp
)
target_link_libraries(wrinkles_test PRIVATE cb_perception_wrinkles opencv_imgproc)

# End to end through ComputeSurfaceMaps, once the surface library exists in the tree.
if(TARGET cb_perception_surface)
  cb_add_test(wrinkles_e2e_test wrinkles_e2e_test.cpp)
  target_link_libraries(wrinkles_e2e_test PRIVATE cb_perception_wrinkles cb_perception_surface
                        opencv_imgproc)
endif()
