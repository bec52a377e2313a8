# cb_grasp_report: the grasping benchmark's records -> tables, CSVs, plots (no simulator).
# cb_grasp_suite: items, the grasp trial on the simulated cell with arms, the suite.
add_library(cb_grasp_report grasp_report.cpp grasp_items.cpp)
target_include_directories(cb_grasp_report PUBLIC ${CB_SOURCE_ROOT})
target_link_libraries(cb_grasp_report PUBLIC cb_report cb_stats cb_cell
                      nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_compile_definitions(cb_grasp_report PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
cb_warnings(cb_grasp_report)

if(TARGET cb_sim_robot AND TARGET cb_sim_cell AND TARGET cb_flatten_suite)
  add_library(cb_grasp_suite grasp_trial.cpp grasp_suite.cpp)
  target_link_libraries(cb_grasp_suite PUBLIC cb_grasp_report cb_policy_grasping cb_runner
                        cb_perception cb_sim_cell cb_flatten_suite spdlog::spdlog)
  target_compile_definitions(cb_grasp_suite PRIVATE CB_SOURCE_DIR="${CB_SOURCE_ROOT}")
  cb_warnings(cb_grasp_suite)
endif()
