# cb_flatten: the single-arm flattening loop. cb_flatten_suite: the suite over the simulated cell
# (flatten8, random:N) and the CI flatness regression.
add_library(cb_flatten flatten_loop.cpp)
target_include_directories(cb_flatten PUBLIC ${CB_SOURCE_ROOT})
target_link_libraries(cb_flatten PUBLIC cb_cell cb_policies nlohmann_json::nlohmann_json
                      opencv_imgproc)
cb_warnings(cb_flatten)

add_library(cb_flatten_suite flatten_suite.cpp regression.cpp)
target_link_libraries(cb_flatten_suite PUBLIC cb_flatten cb_runner cb_report cb_perception
                      cb_sim_cell spdlog::spdlog opencv_imgcodecs)
target_compile_definitions(cb_flatten_suite PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
cb_warnings(cb_flatten_suite)
