cmake_minimum_required(VERSION 3.25)
project(clothbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(CB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# libFuzzer targets of the file readers (fuzz/, docs/fuzzing.md). Needs clang; every target of
# the build is then compiled with coverage, ASan and UBSan, so that UB inside our readers is
# caught and not only in the fuzz drivers. Use a separate build folder (scripts/fuzz.sh).
option(CB_BUILD_FUZZERS "Build the libFuzzer targets (clang, sanitizers on everything)" OFF)
if(CB_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CB_BUILD_FUZZERS needs clang (configure with CC=clang CXX=clang++)")
  endif()
  set(CB_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  add_compile_options(${CB_SANITIZE} -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  add_link_options(${CB_SANITIZE})
endif()

# Warnings on for our code only (targets created through cb_warnings).
function(cb_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# Adds each listed sub-folder that has a CMakeLists.txt, so that parts of the tree can grow
# independently (each folder owns its own targets).
# CB_SKIP_DIRS (paths relative to the source root) leaves folders out, e.g. while one is mid-edit.
set(CB_SKIP_DIRS "" CACHE STRING "Folders (relative to the source root) to leave out")
function(cb_add_subdirs)
  foreach(dir ${ARGN})
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    if(rel IN_LIST CB_SKIP_DIRS)
      message(STATUS "leaving out ${rel} (CB_SKIP_DIRS)")
    elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenCV: Debian's per-module -dev packages (core, imgproc, imgcodecs) ship no CMake config or
# pkg-config file (that comes with libopencv-dev, which pulls in Qt/GTK), so import them here.
find_path(CB_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs)
  find_library(CB_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(opencv_${module} SHARED IMPORTED)
  set_target_properties(opencv_${module} PROPERTIES
    IMPORTED_LOCATION ${CB_OPENCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${CB_OPENCV_INCLUDE_DIR})
endforeach()
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
# Bullet: Debian ships float (bullet.pc) and double builds; we use float, whose define set
# (none) must match the library.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

set(CB_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
# The shared data folder (real depth maps) beside the clone, used by some tests.
set(CB_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared CACHE PATH "shared/ folder beside the clone")

if(CB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(cell)
cb_add_subdirs(robot)
add_subdirectory(sim)
add_subdirectory(perception)
cb_add_subdirs(policies)
add_subdirectory(benchmarks)
add_subdirectory(apps)
if(CB_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(CB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
