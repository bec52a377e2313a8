cb_add_test(perception_surface_test
  bspline_test.cpp
  curvature_test.cpp
  ridges_test.cpp
  robustness_test.cpp
)
target_link_libraries(perception_surface_test PRIVATE cb_perception_surface)
