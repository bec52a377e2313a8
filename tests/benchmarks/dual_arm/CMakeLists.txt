cb_add_test(dual_arm_bench_test states_test.cpp dual_arm_report_test.cpp)
target_link_libraries(dual_arm_bench_test PRIVATE cb_dual_arm_states cb_dual_arm_report)

if(TARGET cb_dual_arm AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dual_arm_loop_test.cpp)
  cb_add_test(dual_arm_loop_test dual_arm_loop_test.cpp)
  target_link_libraries(dual_arm_loop_test PRIVATE cb_dual_arm)
endif()
