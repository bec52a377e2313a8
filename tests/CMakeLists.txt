# One test executable per folder of the tree; tests mirror the source layout.
function(cb_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    CB_SOURCE_DIR="${CB_SOURCE_ROOT}" CB_SHARED_DIR="${CB_SHARED_DIR}")
  cb_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "CLOTHBENCH_DATA_DIR=${CB_BUILD_DATA_DIR}")
endfunction()

# The core's tests (no Bullet, no OSMesa), then those of the simulated cell, suites and program.
cb_add_subdirs(cell robot hardware perception perception/surface perception/segment
               perception/wrinkles perception/baseline perception/flatness perception/recognition
               policies policies/grasping policies/dual_arm benchmarks
               benchmarks/runner benchmarks/suite benchmarks/cluster benchmarks/episode benchmarks/stats benchmarks/report
               benchmarks/referee perception/stereo benchmarks/stereo)
if(CLOTHBENCH_WITH_SIM)
  cb_add_subdirs(sim sim/render sim/sensors sim/robot benchmarks/flatten benchmarks/grasp benchmarks/dual_arm
                 benchmarks/states apps results)
endif()
