cb_add_test(sim_test
  material_test.cpp
  cloth_world_test.cpp
  actions_test.cpp
  snapshot_test.cpp
  crumple_test.cpp
  garment_test.cpp
  layer_contact_test.cpp
)
target_link_libraries(sim_test PRIVATE cb_sim)
# The simulated clothes dataset (sim/clothes_dataset.h; docs/recognition.md "Simulated dataset").
if(TARGET cb_clothes_dataset)
  cb_add_test(sim_clothes_dataset_test clothes_dataset_test.cpp)
  target_link_libraries(sim_clothes_dataset_test PRIVATE cb_clothes_dataset
                        cb_perception_recognition_features opencv_imgcodecs)
endif()
if(TARGET cb_sim_cell)
  cb_add_test(sim_cell_test sim_cell_test.cpp)
  target_link_libraries(sim_cell_test PRIVATE cb_sim_cell cb_cell_factory)
endif()
# friction-limited grasps (ClothWorldOptions::grip_normal_force, docs/simulation.md)
cb_add_test(sim_grip_test grip_slip_test.cpp)
target_link_libraries(sim_grip_test PRIVATE cb_sim)
