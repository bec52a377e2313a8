cb_add_benchmark(sim_speed sim_speed.cpp)
target_link_libraries(sim_speed PRIVATE cb_sim)
target_compile_definitions(sim_speed PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")

# the simulated arms: one grasp cycle (sim/robot, SimCell with the URDF)
if(TARGET cb_sim_robot AND TARGET cb_sim_cell)
  cb_add_benchmark(sim_robot_speed sim_robot_speed.cpp)
  target_link_libraries(sim_robot_speed PRIVATE cb_sim_cell cb_sim_robot)
  target_compile_definitions(sim_robot_speed PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
endif()

# layer contact models against each other: penetration, drift at rest, step cost (own timing)
add_executable(self_collision_speed self_collision_speed.cpp)
target_link_libraries(self_collision_speed PRIVATE cb_sim)
cb_warnings(self_collision_speed)

# A peer, side by side: the same cloth stepped in MuJoCo's grid composite (Debian libmujoco-dev,
# MuJoCo 2.2.2) and in our world, in one run (docs/simulation.md "A peer: MuJoCo"). Found by
# header and library: Debian's mujocoConfig.cmake names include folders it does not install.
find_path(CB_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(CB_MUJOCO_LIBRARY mujoco)
if(CB_MUJOCO_INCLUDE AND CB_MUJOCO_LIBRARY)
  add_executable(mujoco_peer mujoco_peer.cpp)
  target_include_directories(mujoco_peer SYSTEM PRIVATE ${CB_MUJOCO_INCLUDE})
  target_link_libraries(mujoco_peer PRIVATE cb_sim ${CB_MUJOCO_LIBRARY})
  target_compile_definitions(mujoco_peer PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
  cb_warnings(mujoco_peer)
else()
  message(STATUS "mujoco_peer left out: MuJoCo 2.2 (Debian libmujoco-dev: mujoco/mujoco.h and "
                 "libmujoco) not found; scripts/setup.sh installs it")
endif()
