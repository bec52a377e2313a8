# cb_policy_grasping: heuristic garment grasping (thesis 4.5.1). The pose geometry and the
# strategies need only cell/ and perception types; the planner needs the robot library.
add_library(cb_policy_grasping grasp_poses.cpp strategy.cpp)
target_include_directories(cb_policy_grasping PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_policy_grasping PUBLIC cb_cell cb_policies Eigen3::Eigen)
if(TARGET cb_robot)
  target_sources(cb_policy_grasping PRIVATE grasp_planner.cpp grasping_policy.cpp)
  target_link_libraries(cb_policy_grasping PUBLIC cb_robot)
  target_compile_definitions(cb_policy_grasping PUBLIC CB_HAVE_GRASP_PLANNER=1)
endif()
cb_warnings(cb_policy_grasping)
