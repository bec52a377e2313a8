# The clothbench command line: one file per command group, each registering its sub-commands.
add_executable(clothbench
  clothbench/main.cpp
  clothbench/perception_commands.cpp
  clothbench/report_commands.cpp
  clothbench/run_commands.cpp
  clothbench/sim_commands.cpp
  clothbench/dual_arm_commands.cpp
  clothbench/garment_commands.cpp
  clothbench/grasp_commands.cpp
  clothbench/run_folder.cpp
  clothbench/cluster_commands.cpp
  clothbench/calibration_commands.cpp
  clothbench/recognition_commands.cpp
  clothbench/dataset_commands.cpp
)
target_link_libraries(clothbench PRIVATE cb_cell CLI11::CLI11 spdlog::spdlog)
target_link_libraries(clothbench PRIVATE cb_perception cb_perception_stereo nlohmann_json::nlohmann_json)
target_link_libraries(clothbench PRIVATE cb_report cb_suite cb_cluster)
cb_warnings(clothbench)
target_link_libraries(clothbench PRIVATE cb_sim_cell)
target_link_libraries(clothbench PRIVATE cb_flatten_suite cb_state_files)
target_link_libraries(clothbench PRIVATE cb_grasp_report)
if(TARGET cb_grasp_suite)
  target_link_libraries(clothbench PRIVATE cb_grasp_suite)
  target_compile_definitions(clothbench PRIVATE CB_WITH_GRASP_SUITE=1)
endif()
# dual-arm flattening suites (clothbench run dual-arm / garments, scenes dual-arm)
target_link_libraries(clothbench PRIVATE cb_dual_arm)

# clothing-recognition features (clothbench recognition features)
target_link_libraries(clothbench PRIVATE cb_perception_recognition_features)

# simulated clothes dataset (clothbench dataset make)
target_link_libraries(clothbench PRIVATE cb_clothes_dataset)
target_link_libraries(clothbench PRIVATE cb_perception_recognition_experiment)
