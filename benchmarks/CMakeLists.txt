# Google Benchmark programs (speed targets are met here, never in timed unit tests).
function(cb_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  cb_warnings(${name})
endfunction()

cb_add_subdirs(speed/sim speed/render speed/perception speed/perception_parse)
