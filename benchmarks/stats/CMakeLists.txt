# cb_stats: descriptive statistics, Student t and Wilson intervals, the Wilcoxon signed-rank and
# McNemar tests, a seeded bootstrap, and the censoring-aware Kaplan-Meier / log-rank statistics
# used by the benchmark reports (no dependencies beyond the standard library).
add_library(cb_stats stats.cpp survival.cpp)
target_include_directories(cb_stats PUBLIC ${CB_INCLUDE})
cb_warnings(cb_stats)
