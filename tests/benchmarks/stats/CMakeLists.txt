# Tests of benchmarks/stats/: means, confidence intervals, Wilcoxon signed-rank tests.
cb_add_test(stats_test stats_test.cpp)
target_link_libraries(stats_test PRIVATE cb_stats)
