# cb_hardware_cell: the physical cell as a Cell (docs/hardware.md, "The hardware cell"): the
# MotoROS clients and gripper I/O of cb_hardware with a depth sensor (the stereo head of
# cb_hardware_camera). No simulator.
add_library(cb_hardware_cell hardware_cell.cpp)
target_include_directories(cb_hardware_cell PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_hardware_cell PUBLIC cb_hardware cb_cell cb_robot)
cb_warnings(cb_hardware_cell)
