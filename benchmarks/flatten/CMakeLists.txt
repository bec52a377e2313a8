# cb_flatten: the single-arm flattening loop (and, below, the flatten8 suite once the simulated
# cell and the composed parse exist).
add_library(cb_flatten flatten_loop.cpp)
target_include_directories(cb_flatten PUBLIC ${CB_SOURCE_ROOT})
target_link_libraries(cb_flatten PUBLIC cb_cell cb_policies nlohmann_json::nlohmann_json
                      opencv_imgproc)
cb_warnings(cb_flatten)
