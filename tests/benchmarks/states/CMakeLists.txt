# Tests of benchmarks/states/: the benchmark's crumpled states (crumpled by the referee's
# measure) and the committed eight reproduced bit for bit.
cb_add_test(crumpled_state_test crumpled_state_test.cpp)
target_link_libraries(crumpled_state_test PRIVATE cb_state_files cb_sim)
