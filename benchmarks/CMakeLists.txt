# benchmarks/: the suites (flatten8, ...), the trial runner, statistics and report writers, and
# the Google Benchmark speed programs under speed/ (speed targets are met there, never in tests).
cb_add_subdirs(stats referee report runner episode states suite cluster flatten grasp dual_arm)
# stereo/: the matcher's evaluation on Middlebury pairs; speed/stereo and speed/recognition:
# timing programs that need neither the simulator nor Google Benchmark.
cb_add_subdirs(stereo speed/stereo speed/recognition)

if(CB_BUILD_BENCHMARKS AND CLOTHBENCH_WITH_SIM)
  function(cb_add_benchmark name)
    add_executable(${name} ${ARGN})
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
    cb_warnings(${name})
  endfunction()

  cb_add_subdirs(speed/sim speed/render speed/perception speed/perception_parse speed/robot)
  cb_add_subdirs(speed/pcl_compare)
endif()

# The hardware link's loopback latency (a plain timing program; needs no simulator).
if(CB_BUILD_BENCHMARKS)
  cb_add_subdirs(speed/hardware)
endif()
