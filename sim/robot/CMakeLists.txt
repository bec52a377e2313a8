# cb_sim_robot: the URDF arms and grippers in the simulated cell (grasp model, motion execution
# on the cloth world, robot meshes for the depth camera). Needs the kinematic model (cb_robot).
if(TARGET cb_robot AND TARGET cb_render)
  add_library(cb_sim_robot
    gripper.cpp
    robot_mesh.cpp
    sim_arms.cpp
  )
  target_link_libraries(cb_sim_robot PUBLIC cb_sim cb_robot cb_render Eigen3::Eigen)
  # SimCell builds its arms only when this library exists (sim/sim_cell.cpp)
  target_compile_definitions(cb_sim_robot PUBLIC CB_WITH_SIM_ROBOT=1)
  cb_warnings(cb_sim_robot)
endif()
