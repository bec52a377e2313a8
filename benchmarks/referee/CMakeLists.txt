# cb_referee: figures about the cloth from the simulator's ground truth (coverage, layers,
# wrinkle heights, global flatness of an ideal render), independent of every perception method.
add_library(cb_referee referee.cpp)
target_include_directories(cb_referee PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_referee PUBLIC cb_cell cb_perception nlohmann_json::nlohmann_json)
cb_warnings(cb_referee)
