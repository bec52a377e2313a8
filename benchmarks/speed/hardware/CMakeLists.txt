add_executable(hardware_latency hardware_latency.cpp)
target_link_libraries(hardware_latency PRIVATE cb_hardware cb_robot spdlog::spdlog)
cb_warnings(hardware_latency)
