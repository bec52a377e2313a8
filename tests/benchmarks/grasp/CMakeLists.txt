cb_add_test(grasp_bench_test grasp_items_test.cpp grasp_report_test.cpp)
target_link_libraries(grasp_bench_test PRIVATE cb_grasp_report cb_runner cb_sim)

# A real trial end to end (needs the simulated arms: cb_grasp_suite).
if(TARGET cb_grasp_suite)
  cb_add_test(grasp_trial_test grasp_trial_test.cpp)
  target_link_libraries(grasp_trial_test PRIVATE cb_grasp_suite)
endif()
