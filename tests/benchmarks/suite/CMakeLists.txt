cb_add_test(suite_test shard_merge_test.cpp)
target_link_libraries(suite_test PRIVATE cb_suite)
