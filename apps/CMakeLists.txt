# The clothbench command line: one file per command group, each registering its sub-commands.
add_executable(clothbench
  clothbench/main.cpp
)
target_link_libraries(clothbench PRIVATE cb_cell CLI11::CLI11 spdlog::spdlog)
cb_warnings(clothbench)
