cb_add_test(policy_grasping_test grasp_poses_test.cpp)
target_link_libraries(policy_grasping_test PRIVATE cb_policy_grasping)
# The planner is built only with the robot library (policies/grasping/CMakeLists.txt).
if(TARGET cb_robot)
  cb_add_test(policy_grasp_planner_test grasp_planner_test.cpp)
  target_link_libraries(policy_grasp_planner_test PRIVATE cb_policy_grasping)
endif()
