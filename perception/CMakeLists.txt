# The shared perception core, one library per stage group (each folder owns its CMakeLists):
#   surface/   cb_perception_surface   fit, derivatives, curvatures, shape index, ridges, contours
#   wrinkles/  cb_perception_wrinkles  tracking, grouping, splitting, triplets, grasp candidates
#   baseline/  cb_perception_baseline  clustering baseline (thesis 3.4)
#   flatness/  cb_perception_flatness  global / local flatness, coverage
#   segment/   cb_perception_segment   cloth mask from depth alone (table plane)
#   stereo/    cb_perception_stereo    C3D-style stereo matcher, calibration, triangulation
#   recognition/  cb_perception_recognition_*  clothing recognition (ch. 5-6): classifiers
# and cb_perception (this folder's parse.cpp etc.) which composes them.
cb_add_subdirs(surface wrinkles baseline flatness segment stereo recognition)

# cb_perception: the composed parse (parse.h) and its pictures (viz/), over every stage library.
add_library(cb_perception
  parse.cpp
  viz/viz.cpp
)
target_link_libraries(cb_perception PUBLIC cb_perception_surface cb_perception_wrinkles
                      cb_perception_baseline cb_perception_flatness cb_perception_segment opencv_imgproc opencv_imgcodecs
                      PRIVATE nlohmann_json::nlohmann_json)
cb_warnings(cb_perception)
