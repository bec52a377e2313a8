# cb_flatten_suite: the flattening benchmark (flatten8, random:N) on the episode layer, and the
# CI flatness regression.
if(NOT TARGET cb_cell_factory)
  return()
endif()
add_library(cb_flatten_suite flatten_suite.cpp regression.cpp)
target_include_directories(cb_flatten_suite PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_flatten_suite PUBLIC cb_suite cb_episode cb_runner cb_report cb_perception
                      cb_policies cb_cell_factory cb_state_files cb_episode_pictures spdlog::spdlog
                      opencv_imgcodecs)
cb_warnings(cb_flatten_suite)
