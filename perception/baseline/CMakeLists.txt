# cb_perception_baseline: the clustering-based wrinkle baseline (thesis 3.4, Eq. 3.1, Alg. 1).
add_library(cb_perception_baseline
  clustering.cpp
  reference_plane.cpp
)
target_link_libraries(cb_perception_baseline PUBLIC cb_cell opencv_core opencv_imgproc)
cb_warnings(cb_perception_baseline)
