cmake_minimum_required(VERSION 3.22)
project(cosmos VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COSMOS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(COSMOS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)

# Every include is rooted at the repository: #include "core/model.hpp".
add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(fields)
add_subdirectory(planner)
add_subdirectory(app)

if(COSMOS_BUILD_TESTS OR COSMOS_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
