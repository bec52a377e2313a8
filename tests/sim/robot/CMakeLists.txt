if(TARGET cb_sim_robot AND TARGET cb_sim_cell)
  cb_add_test(sim_robot_test gripper_mesh_test.cpp sim_arms_test.cpp)
  target_link_libraries(sim_robot_test PRIVATE cb_sim_cell cb_sim_robot)
endif()
