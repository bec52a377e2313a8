# Speed of the recognition classifiers (docs/recognition.md, "Speed"): a plain timing program
# (wall and CPU time), no Google Benchmark, so it builds without the simulator.
add_executable(gp_speed gp_speed.cpp)
target_link_libraries(gp_speed PRIVATE cb_perception_recognition_classify)
cb_warnings(gp_speed)
