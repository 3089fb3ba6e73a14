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

# AddressSanitizer and UndefinedBehaviorSanitizer on everything (a build of CI's), every UB report
# fatal so that the test showing it fails.
option(COSMOS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(COSMOS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
  # Eigen 3.4 takes its hand-made aligned malloc when GCC defines __SANITIZE_ADDRESS__, but Debian's
  # libompl was built with plain malloc: a matrix made in libompl and freed by an OMPL destructor
  # inlined in our code was freed wrongly (ASan: a free or read outside the allocation, in
  # ~RealVectorRandomLinearProjectionEvaluator). ASan's malloc is 16-byte aligned, like glibc's.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# libFuzzer harnesses (tests/fuzz, clang only); the libraries get libFuzzer's coverage hooks.
option(COSMOS_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang)" OFF)
if(COSMOS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "COSMOS_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)

# Every include is rooted at the repository: #include "core/model.hpp".
add_subdirectory(core)
add_subdirectory(collision)
add_subdirectory(fields)
add_subdirectory(planner)
add_subdirectory(app)

if(COSMOS_BUILD_TESTS OR COSMOS_BUILD_BENCHMARKS OR COSMOS_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
