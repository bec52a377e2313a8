# Speed of the recognition classifiers (docs/recognition.md, "Speed"): a plain timing program
# (wall and CPU time), no Google Benchmark, so it builds without the simulator.
add_executable(gp_speed gp_speed.cpp)
target_link_libraries(gp_speed PRIVATE cb_perception_recognition_classify)
cb_warnings(gp_speed)
# Speed of the recognition features per depth map (VGA and 16 MP synthetic crumpled cloth).
add_executable(feature_speed feature_speed.cpp)
target_link_libraries(feature_speed PRIVATE cb_perception_recognition_features)
target_include_directories(feature_speed PRIVATE ${CB_SOURCE_ROOT})
cb_warnings(feature_speed)
