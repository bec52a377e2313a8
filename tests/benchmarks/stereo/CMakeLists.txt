# Disparity error figures (benchmarks/stereo/disparity_metrics.h) on hand-counted maps.
cb_add_test(benchmarks_stereo_metrics_test disparity_metrics_test.cpp)
target_link_libraries(benchmarks_stereo_metrics_test PRIVATE cb_stereo_metrics)
