# Tests of benchmarks/: statistics and the flattening report.
cb_add_test(stats_test stats_test.cpp)
target_link_libraries(stats_test PRIVATE cb_stats)

cb_add_test(flatten_report_test flatten_report_test.cpp svg_test.cpp)
target_link_libraries(flatten_report_test PRIVATE cb_report)
