# A peer, side by side: the same cloth stepped in MuJoCo's grid composite (Debian libmujoco-dev,
# MuJoCo 2.2.2) and in our world, in one run (docs/simulation.md "A peer: MuJoCo"). Found by
# header and library: Debian's mujocoConfig.cmake names include folders it does not install.
find_path(CB_MUJOCO_INCLUDE mujoco/mujoco.h)
find_library(CB_MUJOCO_LIBRARY mujoco)
if(CB_MUJOCO_INCLUDE AND CB_MUJOCO_LIBRARY)
  add_executable(cloth_peer_speed cloth_peer_speed.cpp)
  target_include_directories(cloth_peer_speed SYSTEM PRIVATE ${CB_MUJOCO_INCLUDE})
  target_link_libraries(cloth_peer_speed PRIVATE cb_sim ${CB_MUJOCO_LIBRARY})
  cb_warnings(cloth_peer_speed)
else()
  message(STATUS "cloth_peer_speed left out: MuJoCo (libmujoco-dev) not found")
endif()
