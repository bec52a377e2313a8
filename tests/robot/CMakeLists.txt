cb_add_test(robot_test robot_model_test.cpp ik_test.cpp collision_test.cpp trajectory_test.cpp)
target_link_libraries(robot_test PRIVATE cb_robot)
