# cb_perception_recognition_experiment: cross-validation by item on feature files, confusion
# matrices, per-block and confidence studies (docs/recognition.md, "Experiments").
add_library(cb_perception_recognition_experiment group_cv.cpp)
target_include_directories(cb_perception_recognition_experiment PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_perception_recognition_experiment PUBLIC
  cb_perception_recognition_classify cb_perception_recognition_features
  PRIVATE opencv_imgproc opencv_imgcodecs)
cb_warnings(cb_perception_recognition_experiment)
