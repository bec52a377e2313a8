# The clothbench executable, run as a user runs it (its path is compiled in).
cb_add_test(apps_test clothbench_cli_test.cpp)
target_link_libraries(apps_test PRIVATE cb_cell cb_episode opencv_core opencv_imgcodecs)
target_compile_definitions(apps_test PRIVATE CB_CLOTHBENCH_EXE="$<TARGET_FILE:clothbench>")
add_dependencies(apps_test clothbench)
if(TARGET cb_grasp_suite)
  target_compile_definitions(apps_test PRIVATE CB_WITH_GRASP_SUITE=1)
endif()
