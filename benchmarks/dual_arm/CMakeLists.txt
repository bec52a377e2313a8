# The dual-arm flattening benchmarks (thesis 4.6.2): cloth-state generators (cb_dual_arm_states),
# the report from trials.jsonl (cb_dual_arm_report), and, when the robot exists, the flattening
# loop with the robot and the suites benchmark8 / towels / garments (cb_dual_arm).
if(TARGET cb_sim)
  add_library(cb_dual_arm_states states.cpp)
  target_include_directories(cb_dual_arm_states PUBLIC ${CB_INCLUDE})
  target_link_libraries(cb_dual_arm_states PUBLIC cb_sim nlohmann_json::nlohmann_json)
  cb_warnings(cb_dual_arm_states)
endif()

add_library(cb_dual_arm_report dual_arm_report.cpp)
target_include_directories(cb_dual_arm_report PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_dual_arm_report PUBLIC cb_report cb_stats cb_episode nlohmann_json::nlohmann_json)
cb_warnings(cb_dual_arm_report)

if(TARGET cb_robot AND TARGET cb_cell_factory)
  add_library(cb_dual_arm dual_arm_suite.cpp)
  target_link_libraries(cb_dual_arm PUBLIC cb_policy_dual_arm cb_perception cb_suite cb_episode
                        cb_dual_arm_states cb_dual_arm_report cb_runner cb_cell_factory cb_episode_pictures
                        cb_state_files cb_robot nlohmann_json::nlohmann_json opencv_imgproc
                        opencv_imgcodecs spdlog::spdlog)
  cb_warnings(cb_dual_arm)
endif()
