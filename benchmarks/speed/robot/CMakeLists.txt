cb_add_benchmark(robot_speed robot_speed.cpp)
target_link_libraries(robot_speed PRIVATE cb_robot)
