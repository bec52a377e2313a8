# The simulated cell. render/ (OSMesa depth camera) is its own library, cb_render; the Bullet
# cloth world, actions, snapshots and SimCell form cb_sim.
cb_add_subdirs(render sensors)
find_package(assimp REQUIRED)  # garment flat patterns (OBJ/STL), sim/garment_pattern.cpp
add_library(cb_sim
  cloth_material.cpp
  cloth_world.cpp
  layer_contact.cpp
  actions.cpp
  snapshot.cpp
  crumple.cpp
  garment_pattern.cpp
  cloth_topology.cpp
  perturb.cpp
)
target_include_directories(cb_sim PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_sim PUBLIC cb_cell Eigen3::Eigen PRIVATE PkgConfig::BULLET yaml-cpp
  assimp::assimp)
cb_warnings(cb_sim)

# robot/: the URDF arms and grippers in the cloth world (cb_sim_robot).
cb_add_subdirs(robot)

# SimCell: cb::Cell over the cloth world and the OSMesa depth camera (cb_render).
if(TARGET cb_render)
  add_library(cb_sim_cell sim_cell.cpp)
  target_link_libraries(cb_sim_cell PUBLIC cb_sim cb_render cb_sensors cb_stereo_head)
  if(TARGET cb_sim_robot)
    target_link_libraries(cb_sim_cell PUBLIC cb_sim_robot)
  endif()
  cb_warnings(cb_sim_cell)
endif()

# The simulated clothes dataset (clothbench dataset make; docs/recognition.md "Simulated dataset").
if(TARGET cb_render)
  add_library(cb_clothes_dataset clothes_dataset.cpp)
  target_link_libraries(cb_clothes_dataset PUBLIC cb_sim PRIVATE cb_render cb_sensors opencv_imgcodecs opencv_imgproc
                        nlohmann_json::nlohmann_json)
  cb_warnings(cb_clothes_dataset)
endif()
