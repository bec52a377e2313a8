# The composed parse (perception/parse.h), its JSON and pictures, on synthetic and real maps.
cb_add_test(perception_parse_test parse_test.cpp noise_parse_test.cpp)
target_link_libraries(perception_parse_test PRIVATE cb_perception nlohmann_json::nlohmann_json)
# `clothbench parse` end to end (bad input must give exit code 1 and a clear message).
if(TARGET clothbench)
  cb_add_test(perception_cli_test cli_test.cpp)
  target_link_libraries(perception_cli_test PRIVATE cb_cell)
  target_compile_definitions(perception_cli_test PRIVATE CB_CLOTHBENCH="$<TARGET_FILE:clothbench>")
  add_dependencies(perception_cli_test clothbench)
endif()
