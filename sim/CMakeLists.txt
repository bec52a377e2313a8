# The simulated cell. render/ (OSMesa depth camera) is its own library, cb_render; the Bullet
# cloth world, actions, snapshots and SimCell form cb_sim.
cb_add_subdirs(render)
add_library(cb_sim
  cloth_material.cpp
  cloth_world.cpp
  actions.cpp
  snapshot.cpp
  crumple.cpp
)
target_include_directories(cb_sim PUBLIC ${CB_SOURCE_ROOT})
target_link_libraries(cb_sim PUBLIC cb_cell Eigen3::Eigen PRIVATE PkgConfig::BULLET yaml-cpp)
cb_warnings(cb_sim)
