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
# OFF: only the core (cell and its file formats, perception, robot, policies, the episode layer,
# records and reports) without Bullet and OSMesa, for a project that parses its own robot's depth
# maps; the simulated cell, the suites and the command line need ON.
option(CLOTHBENCH_WITH_SIM "Build the simulated cell, the suites and the clothbench program" ON)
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
if(CLOTHBENCH_WITH_SIM)
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()

# The Python module `clothbench` (python/, docs/python.md): pybind11 and numpy from Debian
# (python3-pybind11, python3-numpy). It needs the simulated cell, so it is on by default only
# when the simulator is built and pybind11 is found. The static libraries it links are then
# compiled position-independent so that they can go into a shared module.
# Debian's python3-numpy and python3-pybind11 belong to the system interpreter; prefer it over
# another python3 earlier on PATH (pyenv, a venv) unless Python3_EXECUTABLE is given.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG QUIET)
set(CB_PYTHON_DEFAULT OFF)
if(CLOTHBENCH_WITH_SIM AND pybind11_FOUND AND Python3_FOUND)
  set(CB_PYTHON_DEFAULT ON)
endif()
option(CB_BUILD_PYTHON "Build the clothbench Python module (needs pybind11 and the simulator)"
       ${CB_PYTHON_DEFAULT})
if(CB_BUILD_PYTHON)
  if(NOT CLOTHBENCH_WITH_SIM)
    message(FATAL_ERROR "CB_BUILD_PYTHON needs CLOTHBENCH_WITH_SIM=ON")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "CB_BUILD_PYTHON needs pybind11 (Debian: python3-pybind11 pybind11-dev)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(CB_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
include(GNUInstallDirs)
# Include folders of every library: the source root in the build tree, include/clothbench when
# installed.
set(CB_INCLUDE $<BUILD_INTERFACE:${CB_SOURCE_ROOT}>
               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/clothbench>)
# The data folder (cell/data_dir.h): programs find <their folder>/../share/clothbench; in the
# build tree that folder links to the source's scenes/ and urdf/.
set(CB_BUILD_DATA_DIR ${CMAKE_BINARY_DIR}/share/clothbench)
file(MAKE_DIRECTORY ${CB_BUILD_DATA_DIR})
foreach(d scenes urdf)
  if(NOT EXISTS ${CB_BUILD_DATA_DIR}/${d})
    file(CREATE_LINK ${CB_SOURCE_ROOT}/${d} ${CB_BUILD_DATA_DIR}/${d} SYMBOLIC)
  endif()
endforeach()
# The shared data folder (real depth maps) beside the clone, used by some tests.
set(CB_SHARED_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared CACHE PATH "shared/ folder beside the clone")

if(CB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(cell)
cb_add_subdirs(robot hardware)
if(CLOTHBENCH_WITH_SIM)
  add_subdirectory(sim)
  add_subdirectory(cell_factory)
endif()
add_subdirectory(perception)
cb_add_subdirs(policies)
add_subdirectory(benchmarks)
if(CLOTHBENCH_WITH_SIM)
  add_subdirectory(apps)
endif()
if(CB_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(CB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(CB_BUILD_PYTHON)
  add_subdirectory(python)  # after enable_testing(): it registers the pytest run
endif()

# Install (cmake --install): the libraries as clothbench::<name> (cb_perception ->
# clothbench::perception), their headers under include/clothbench, the data folder
# share/clothbench (scenes/, urdf/), the clothbench program, and the CMake package
# (find_package(clothbench); examples/downstream/ shows it).
function(cb_collect_libraries dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(libs "")
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "STATIC_LIBRARY" AND t MATCHES "^cb_")
      list(APPEND libs ${t})
    endif()
  endforeach()
  foreach(d ${subdirs})
    cb_collect_libraries(${d} sub)
    list(APPEND libs ${sub})
  endforeach()
  set(${out} ${libs} PARENT_SCOPE)
endfunction()
cb_collect_libraries(${CMAKE_CURRENT_SOURCE_DIR} CB_LIBRARIES)
foreach(t ${CB_LIBRARIES})
  string(REGEX REPLACE "^cb_" "" name ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${CB_LIBRARIES} EXPORT clothbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clothbench)
install(DIRECTORY cell cell_factory hardware perception policies robot sim benchmarks
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/clothbench
        FILES_MATCHING PATTERN "*.h" PATTERN "speed" EXCLUDE)
install(DIRECTORY scenes urdf DESTINATION ${CMAKE_INSTALL_DATADIR}/clothbench)
if(TARGET clothbench)
  install(TARGETS clothbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT clothbenchTargets NAMESPACE clothbench::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clothbench)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/clothbenchConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/clothbenchConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clothbench)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/clothbenchConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/clothbenchConfig.cmake
              ${CMAKE_BINARY_DIR}/clothbenchConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/clothbench)
