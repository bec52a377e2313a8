# cb_cell_factory: MakeCell(CellSpec), above the backends: the simulated cell, the hardware
# cell and the emulated cell (docs/hardware.md).
add_library(cb_cell_factory make_cell.cpp)
target_include_directories(cb_cell_factory PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_cell_factory PUBLIC cb_cell nlohmann_json::nlohmann_json
                      PRIVATE cb_sim_cell cb_hardware_cell cb_hardware_camera cb_emulated_cell
                              cb_perception_stereo)
cb_warnings(cb_cell_factory)
