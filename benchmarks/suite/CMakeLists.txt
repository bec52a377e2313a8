# cb_suite: the suite harness (trial list -> run.json, trials.jsonl, report).
# The git revision is taken at configure time (no program shells out to git at run time).
execute_process(COMMAND git -C ${CB_SOURCE_ROOT} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE CB_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE cb_git_result)
if(NOT cb_git_result EQUAL 0 OR CB_GIT_REVISION STREQUAL "")
  set(CB_GIT_REVISION "unknown")
endif()
add_library(cb_suite suite.cpp merge.cpp)
target_include_directories(cb_suite PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_suite PUBLIC cb_episode cb_runner PRIVATE spdlog::spdlog)
set_source_files_properties(suite.cpp PROPERTIES COMPILE_DEFINITIONS
                            CB_GIT_REVISION="${CB_GIT_REVISION}")
cb_warnings(cb_suite)
