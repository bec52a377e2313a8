cb_add_test(dual_arm_policy_test wrinkle_geometry_test.cpp pose_exploration_test.cpp
            flattening_poses_test.cpp)
target_link_libraries(dual_arm_policy_test PRIVATE cb_policy_dual_arm)
