cb_add_test(runner_test trial_runner_test.cpp)
# cb_report only reads the files back (the readers' view of a resumed file).
target_link_libraries(runner_test PRIVATE cb_runner cb_report)
