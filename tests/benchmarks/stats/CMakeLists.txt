# Tests of benchmarks/stats/: means, confidence intervals, Wilcoxon signed-rank, Wilson and
# McNemar, the bootstrap (stats_test.cpp); Kaplan-Meier, quantiles, RMST, log-rank
# (survival_test.cpp).
cb_add_test(stats_test stats_test.cpp survival_test.cpp)
target_link_libraries(stats_test PRIVATE cb_stats)
