cb_add_test(cell_test camera_model_test.cpp io_test.cpp action_test.cpp cell_yaml_test.cpp)
target_link_libraries(cell_test PRIVATE cb_cell)
