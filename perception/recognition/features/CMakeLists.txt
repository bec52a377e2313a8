# cb_perception_recognition_features: the clothing-recognition features of thesis 5.3.3-5.3.4
# (docs/recognition.md, "Features"): shape-index histogram, multi-scale LBP, TSD, BSP descriptors
# with a k-means codebook and LLC coding, the fused L-S-T-B vector, feature files and the
# CloPeMa dataset loader. Reuses cb_perception_surface for every surface map.
add_library(cb_perception_recognition_features
  bsp.cpp
  codebook.cpp
  dataset.cpp
  extract.cpp
  feature_file.cpp
  finddd.cpp
  fusion.cpp
  lbp.cpp
  shape_index_histogram.cpp
  tsd.cpp
)
target_include_directories(cb_perception_recognition_features PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_perception_recognition_features PUBLIC cb_perception_surface cb_cell
                      opencv_core opencv_imgproc opencv_imgcodecs Eigen3::Eigen)
cb_warnings(cb_perception_recognition_features)
