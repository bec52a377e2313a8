# Clothing recognition (thesis ch. 5-6): one library per stage group (each folder owns its
# CMakeLists):
#   classify/  cb_perception_recognition_classify  GP (Laplace), SVM (LIBSVM), RF (OpenCV ml),
#              the Classifier interface, model files, cross-validation by group
cb_add_subdirs(classify)
