# The recognition classifiers (perception/recognition/classify, docs/recognition.md).
cb_add_test(perception_recognition_gp_test gp_test.cpp)
target_link_libraries(perception_recognition_gp_test PRIVATE cb_perception_recognition_classify)
target_include_directories(perception_recognition_gp_test PRIVATE ${CB_SOURCE_ROOT})
