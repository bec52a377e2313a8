# Clothing recognition (thesis ch. 5-6): one library per stage group (each folder owns its
# CMakeLists):
#   classify/  cb_perception_recognition_classify  GP (Laplace), SVM (LIBSVM), RF (OpenCV ml),
#              the Classifier interface, model files, cross-validation by group
#   features/  cb_perception_recognition_features  SI, LBP, TSD, BSP + LLC, L-S-T-B fusion,
#              feature files, the clothes-dataset loader (docs/recognition.md, "Features")
#   experiment/ cb_perception_recognition_experiment  cross-validation by item on feature files
cb_add_subdirs(classify features experiment)
