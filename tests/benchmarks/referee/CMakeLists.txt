# Tests of benchmarks/referee/: coverage, layers, wrinkle heights and the ideal render on cloth
# shapes with known answers (a flat sheet, one fold, Gaussian ridges).
cb_add_test(referee_test referee_test.cpp)
target_link_libraries(referee_test PRIVATE cb_referee)
