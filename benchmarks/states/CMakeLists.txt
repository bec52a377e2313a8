# cb_state_files: benchmark cloth states made on demand as snapshot files (the simulator's
# generators behind a recipe, so that suites name no simulator type).
if(NOT TARGET cb_sim)
  return()
endif()
add_library(cb_state_files state_files.cpp crumpled_state.cpp)
target_include_directories(cb_state_files PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_state_files PUBLIC cb_sim PRIVATE cb_referee cb_dual_arm_states)
cb_warnings(cb_state_files)
