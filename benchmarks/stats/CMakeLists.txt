# cb_stats: descriptive statistics, Student t intervals and the Wilcoxon signed-rank test used
# by the benchmark reports (no dependencies beyond the standard library).
add_library(cb_stats stats.cpp)
target_include_directories(cb_stats PUBLIC ${CB_INCLUDE})
cb_warnings(cb_stats)
