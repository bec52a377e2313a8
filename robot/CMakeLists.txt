# cb_robot: the dual-arm cell's kinematic model (urdf/clopema.urdf through urdfdom), IK,
# collision checks and trajectories. No Bullet: policies/ and sim/ share it.
find_package(urdfdom REQUIRED)
find_package(assimp REQUIRED)
add_library(cb_robot
  robot_model.cpp
  ik.cpp
  collision.cpp
  trajectory.cpp
)
target_include_directories(cb_robot PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_robot PUBLIC cb_cell Eigen3::Eigen
                               PRIVATE urdfdom::urdfdom_model assimp::assimp)
cb_warnings(cb_robot)
