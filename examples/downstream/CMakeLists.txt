# A separate project using an installed clothbench (cmake --install): it parses a depth map and
# runs one episode on the simulated cell. Build it with
#   cmake -S examples/downstream -B build-downstream -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(clothbench_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(clothbench 0.1 REQUIRED)

add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE clothbench::perception clothbench::episode
                                         clothbench::policies clothbench::cell_factory)
