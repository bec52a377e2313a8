# cb_suite: the suite harness (trial list -> run.json, trials.jsonl, report).
# The git revision is taken at every build (cmake/write_revision.cmake; no program shells out to
# git at run time), so a rebuild without a re-configure still names the right revision.
set(cb_revision_header ${CMAKE_CURRENT_BINARY_DIR}/generated/cb_revision.h)
add_custom_target(cb_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CB_SOURCE_ROOT} -DOUT=${cb_revision_header}
                          -P ${CB_SOURCE_ROOT}/cmake/write_revision.cmake
                  BYPRODUCTS ${cb_revision_header}
                  COMMENT "git revision for run.json"
                  VERBATIM)
add_library(cb_suite suite.cpp merge.cpp)
add_dependencies(cb_suite cb_revision)
target_include_directories(cb_suite PUBLIC ${CB_INCLUDE}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cb_suite PUBLIC cb_episode cb_runner PRIVATE spdlog::spdlog)
cb_warnings(cb_suite)
