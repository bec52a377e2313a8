# cb_grasp_report: the grasping benchmark's records -> tables, CSVs, plots (no simulator).
# cb_grasp_suite: items, the grasp trial (one episode of the grasping policy), the suite.
add_library(cb_grasp_report grasp_report.cpp grasp_items.cpp grasp_record.cpp)
target_include_directories(cb_grasp_report PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_grasp_report PUBLIC cb_report cb_stats cb_cell cb_episode
                      nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
cb_warnings(cb_grasp_report)

if(TARGET cb_policy_grasping AND TARGET cb_cell_factory)
  add_library(cb_grasp_suite grasp_trial.cpp grasp_suite.cpp)
  target_link_libraries(cb_grasp_suite PUBLIC cb_grasp_report cb_policy_grasping cb_runner
                        cb_suite cb_episode cb_perception cb_cell_factory spdlog::spdlog)
  cb_warnings(cb_grasp_suite)
endif()
