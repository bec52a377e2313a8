# Committed results reproduce at HEAD: the records read, and a few trials of every committed
# suite rerun equal to the committed records (timings excluded).
if(TARGET cb_grasp_suite AND TARGET cb_dual_arm)
  cb_add_test(results_reproduce_test reproduce_test.cpp)
  target_link_libraries(results_reproduce_test PRIVATE cb_flatten_suite cb_grasp_suite cb_dual_arm)
endif()
