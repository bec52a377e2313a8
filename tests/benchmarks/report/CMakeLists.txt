# Tests of benchmarks/report/: the flattening report and the SVG plots.
cb_add_test(flatten_report_test flatten_report_test.cpp svg_test.cpp)
target_link_libraries(flatten_report_test PRIVATE cb_report)
# The Kaplan-Meier plot (km_plot.h).
cb_add_test(km_plot_test km_plot_test.cpp)
target_link_libraries(km_plot_test PRIVATE cb_report)
