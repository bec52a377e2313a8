# cb_perception_surface: the surface stages of the geometry-based parse (thesis 3.5, 4.4.1-4.4.3,
# appendix A): pre-processing, B-spline fit, derivatives, curvatures, shape index, ridges, contours.
add_library(cb_perception_surface
  bspline.cpp
  contours.cpp
  curvature.cpp
  derivatives.cpp
  preprocess.cpp
  ridges.cpp
  shape_index.cpp
  surface.cpp
  thinning.cpp
)
target_include_directories(cb_perception_surface PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_perception_surface PUBLIC cb_cell opencv_core opencv_imgproc Eigen3::Eigen)
cb_warnings(cb_perception_surface)
