# cb_perception_recognition_classify: the classifiers of clothing recognition (thesis 5.3.5,
# 5.4.2, 6.3; docs/recognition.md) on feature matrices (rows = samples). Depends on Eigen,
# LIBSVM (Debian libsvm-dev) and OpenCV ml (libopencv-ml-dev) only.
find_path(CB_LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(CB_LIBSVM_LIBRARY svm REQUIRED)
find_library(CB_OPENCV_ml_LIBRARY opencv_ml REQUIRED)
if(NOT TARGET opencv_ml)
  add_library(opencv_ml SHARED IMPORTED)
  set_target_properties(opencv_ml PROPERTIES IMPORTED_LOCATION ${CB_OPENCV_ml_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${CB_OPENCV_INCLUDE_DIR})
endif()
add_library(cb_perception_recognition_classify
  bfgs.cpp
  classifier.cpp
  cross_validation.cpp
  gp_laplace.cpp
  gp_classifier.cpp
  kernels.cpp
  model_file.cpp
  random_forest.cpp
  svm.cpp
)
target_include_directories(cb_perception_recognition_classify PUBLIC ${CB_INCLUDE}
                           PRIVATE ${CB_LIBSVM_INCLUDE_DIR})
target_link_libraries(cb_perception_recognition_classify PUBLIC Eigen3::Eigen opencv_core
                      PRIVATE opencv_ml ${CB_LIBSVM_LIBRARY})
cb_warnings(cb_perception_recognition_classify)
