cmake_minimum_required(VERSION 3.22)
project(tandem VERSION 0.1.0 LANGUAGES CXX)

# Tandem: cooperative USV-UAV navigation over Fast DDS, without ROS.
# The targets and the only direction their dependencies may point (core <-
# dds <- the nodes' DDS-facing code; algorithm libraries free of DDS; nodes
# never include each other) are written in one place: the table in
# tests/tools/check_dependencies.cmake, which the ctest
# Dependencies.IncludesFollowTheWrittenDirection checks on every #include.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TANDEM_BUILD_TESTS "Build the test suite" ON)
option(TANDEM_BUILD_BENCH "Build the benchmarks" ON)
option(TANDEM_WERROR "Treat compiler warnings as errors" OFF)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs dnn calib3d videoio)
find_package(NLopt REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# OMPL 1.5 ships variables, not targets: wrap them once.
add_library(tandem::ompl INTERFACE IMPORTED)
target_include_directories(tandem::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(tandem::ompl INTERFACE ${OMPL_LIBRARIES})
# GeographicLib (libgeographiclib-dev) ships a find module that sets
# variables, outside CMake's module path, and no config or target: wrap them.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
add_library(tandem::geographiclib INTERFACE IMPORTED)
target_include_directories(tandem::geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(tandem::geographiclib INTERFACE ${GeographicLib_LIBRARIES})

# Warnings for the project's own code only (not for generated sources).
add_library(tandem_warnings INTERFACE)
target_compile_options(tandem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${TANDEM_WERROR}>:-Werror>)

add_subdirectory(idl)
add_subdirectory(shared)
add_subdirectory(sim)
add_subdirectory(bridges/otter)
add_subdirectory(bridges/px4)
add_subdirectory(uav_node)
add_subdirectory(usv_node)
add_subdirectory(tools)

if(TANDEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TANDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
