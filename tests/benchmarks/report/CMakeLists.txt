# Tests of benchmarks/report/: the flattening report and the SVG plots.
cb_add_test(flatten_report_test flatten_report_test.cpp svg_test.cpp)
target_link_libraries(flatten_report_test PRIVATE cb_report)
