# cb_hardware: the physical cell's backend (docs/hardware.md): the MotoROS simple_message codec,
# TCP clients of the Motoman controller (state reader, motion client) with their safety checks,
# and the emulated controller the tests drive. Depends on cell/ and robot/, never on sim/.
find_package(Threads REQUIRED)
add_library(cb_hardware
  simple_message/simple_message.cpp
  simple_message/decoder.cpp
  simple_message/link.cpp
  net/tcp.cpp
  motoman/state_reader.cpp
  motoman/motion_client.cpp
  motoman/gripper_io.cpp
  emulator/controller_emulator.cpp
)
target_include_directories(cb_hardware PUBLIC ${CB_INCLUDE})
target_link_libraries(cb_hardware PUBLIC cb_cell cb_robot Threads::Threads PRIVATE spdlog::spdlog)
cb_warnings(cb_hardware)

# The emulated controller as a program, to try the clients without a robot.
add_executable(cb_motoros_emulator emulator/emulator_main.cpp)
target_link_libraries(cb_motoros_emulator PRIVATE cb_hardware CLI11::CLI11)
cb_warnings(cb_motoros_emulator)
add_subdirectory(camera)
add_subdirectory(cell)
