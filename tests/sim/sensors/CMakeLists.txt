# The depth sensor models (sim/sensors/): pure functions on analytic depth images.
cb_add_test(sim_sensors_test xtion_test.cpp)
target_link_libraries(sim_sensors_test PRIVATE cb_sensors)
# The parse and the depth-only mask under the xtion model.
cb_add_test(sim_sensors_parse_test parse_noise_test.cpp)
target_link_libraries(sim_sensors_parse_test PRIVATE cb_sensors cb_perception)
# The simulated stereo head (render, match, triangulate).
if(TARGET cb_stereo_head)
  cb_add_test(stereo_head_test stereo_head_test.cpp)
  target_link_libraries(stereo_head_test PRIVATE cb_stereo_head)
  cb_add_test(stereo_head_parse_test stereo_head_parse_test.cpp)
  target_link_libraries(stereo_head_parse_test PRIVATE cb_stereo_head cb_perception)
endif()
