cb_add_benchmark(sim_speed sim_speed.cpp)
target_link_libraries(sim_speed PRIVATE cb_sim)
target_compile_definitions(sim_speed PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
