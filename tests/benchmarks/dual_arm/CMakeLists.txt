cb_add_test(dual_arm_bench_test states_test.cpp dual_arm_report_test.cpp)
target_link_libraries(dual_arm_bench_test PRIVATE cb_dual_arm_states cb_dual_arm_report)

if(TARGET cb_dual_arm)
  cb_add_test(dual_arm_episode_test dual_arm_episode_test.cpp)
  target_link_libraries(dual_arm_episode_test PRIVATE cb_dual_arm cb_episode cb_episode_pictures
                        cb_sim_cell)
endif()
