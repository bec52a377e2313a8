# cb_runner: parallel, resumable trial runner writing JSON Lines.
add_library(cb_runner trial_runner.cpp shard.cpp)
target_include_directories(cb_runner PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_runner PUBLIC cb_cell nlohmann_json::nlohmann_json spdlog::spdlog)
cb_warnings(cb_runner)
