cb_add_test(flatten_suite_test regression_test.cpp)
target_link_libraries(flatten_suite_test PRIVATE cb_flatten_suite)

# The CI flatness regression: a short deterministic subset of flatten8 compared with the
# committed baseline; fails naming the state that got worse.
# Update deliberately with: clothbench regress flatten --baseline results/flatten8/ci_baseline.json --update
add_test(NAME flatness_regression
         COMMAND clothbench regress flatten
                 --baseline ${CB_SOURCE_ROOT}/results/flatten8/ci_baseline.json
                 --out ${CMAKE_BINARY_DIR}/regress/flatten -j 2)
set_tests_properties(flatness_regression PROPERTIES TIMEOUT 300 PROCESSORS 2)
