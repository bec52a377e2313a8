# cb_emulated_cell: the hardware path end to end against an emulated controller and camera
# double driven by the simulation (docs/hardware.md, "The emulated cell"). The one hardware
# library that depends on the simulator; built only with it.
add_library(cb_emulated_cell emulated_cell.cpp)
target_include_directories(cb_emulated_cell PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_emulated_cell PUBLIC cb_hardware_cell cb_hardware_camera cb_sim_cell)
cb_warnings(cb_emulated_cell)
