# libFuzzer targets, one per file reader (docs/fuzzing.md). Added by the top-level
# CMakeLists.txt when CB_BUILD_FUZZERS is ON; the libraries are then built with the same
# sanitizers (ASan, UBSan) and coverage instrumentation. scripts/fuzz.sh builds and runs them.
function(cb_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  cb_warnings(${name})
endfunction()

cb_add_fuzzer(snapshot_fuzz cb_sim)
cb_add_fuzzer(material_yaml_fuzz cb_sim)
cb_add_fuzzer(garment_pattern_fuzz cb_sim)
cb_add_fuzzer(camera_yaml_fuzz cb_cell)
cb_add_fuzzer(depth_png_fuzz cb_cell)
cb_add_fuzzer(urdf_fuzz cb_robot)
cb_add_fuzzer(trials_reader_fuzz cb_report)
cb_add_fuzzer(simple_message_fuzz cb_hardware)

add_custom_target(cb_fuzzers DEPENDS snapshot_fuzz material_yaml_fuzz garment_pattern_fuzz
  camera_yaml_fuzz depth_png_fuzz urdf_fuzz trials_reader_fuzz simple_message_fuzz)

# Writes the generated seeds of fuzz/corpus/ (small snapshots, cameras, PNG pairs, patterns).
add_executable(cb_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(cb_fuzz_make_seeds PRIVATE cb_sim cb_cell opencv_imgproc)
cb_warnings(cb_fuzz_make_seeds)

# Writes fuzz/corpus/simple_message/ (the Motoman link's decoder; needs only cb_hardware).
add_executable(cb_fuzz_simple_message_seeds simple_message_seeds.cpp)
target_link_libraries(cb_fuzz_simple_message_seeds PRIVATE cb_hardware)
cb_warnings(cb_fuzz_simple_message_seeds)
