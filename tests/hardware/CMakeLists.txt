cb_add_test(hardware_test simple_message_test.cpp motoman_test.cpp gripper_test.cpp)
target_link_libraries(hardware_test PRIVATE cb_hardware)
cb_add_test(hardware_camera_test camera_test.cpp)
target_link_libraries(hardware_camera_test PRIVATE cb_hardware_camera opencv_imgcodecs
                      opencv_imgproc)
cb_add_test(hardware_cell_test hardware_cell_test.cpp)
target_link_libraries(hardware_cell_test PRIVATE cb_hardware_cell opencv_core)
