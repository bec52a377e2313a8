cb_add_test(render_test geometry_test.cpp depth_renderer_test.cpp)
target_link_libraries(render_test PRIVATE cb_render opencv_imgproc)
# The simulated stereo head's renderer (textured pairs, toe-in, distortion).
cb_add_test(stereo_renderer_test stereo_renderer_test.cpp)
target_link_libraries(stereo_renderer_test PRIVATE cb_render opencv_imgproc)
