# The recognition classifiers (perception/recognition/classify, docs/recognition.md).
cb_add_test(perception_recognition_gp_test gp_test.cpp)
target_link_libraries(perception_recognition_gp_test PRIVATE cb_perception_recognition_classify)
target_include_directories(perception_recognition_gp_test PRIVATE ${CB_SOURCE_ROOT})
cb_add_test(perception_recognition_svm_rf_test svm_rf_test.cpp)
target_link_libraries(perception_recognition_svm_rf_test PRIVATE cb_perception_recognition_classify)
target_include_directories(perception_recognition_svm_rf_test PRIVATE ${CB_SOURCE_ROOT})
cb_add_test(perception_recognition_common_test common_test.cpp)
target_link_libraries(perception_recognition_common_test PRIVATE cb_perception_recognition_classify)
target_include_directories(perception_recognition_common_test PRIVATE ${CB_SOURCE_ROOT})
# The recognition features (perception/recognition/features, docs/recognition.md "Features");
# the LBP test compares with VLFeat (Debian libvlfeat-dev).
find_library(CB_VLFEAT_LIBRARY vl)
find_path(CB_VLFEAT_INCLUDE_DIR vl/lbp.h)
cb_add_test(perception_recognition_features_test features_test.cpp)
target_link_libraries(perception_recognition_features_test PRIVATE cb_perception_recognition_features
                      ${CB_VLFEAT_LIBRARY})
target_include_directories(perception_recognition_features_test PRIVATE ${CB_SOURCE_ROOT}
                           ${CB_VLFEAT_INCLUDE_DIR})
cb_add_test(perception_recognition_features_io_test features_io_test.cpp)
target_link_libraries(perception_recognition_features_io_test PRIVATE cb_perception_recognition_features)
target_include_directories(perception_recognition_features_io_test PRIVATE ${CB_SOURCE_ROOT})
