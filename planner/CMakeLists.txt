# cosmos_planner: OMPL joint-space planning, intermediate goals, stall detection. OMPL 1.5 has no
# imported target; its headers and libraries stay private.
find_package(ompl REQUIRED)
# Debian's omplConfig.cmake appends Boost's unversioned .so links to OMPL_LIBRARIES; they exist only
# with the Boost -dev packages. libompl.so records its Boost libraries itself (DT_NEEDED), so paths
# that do not exist are left out.
set(COSMOS_OMPL_LIBRARIES)
foreach(lib IN LISTS OMPL_LIBRARIES)
  if(NOT IS_ABSOLUTE "${lib}" OR EXISTS "${lib}")
    list(APPEND COSMOS_OMPL_LIBRARIES "${lib}")
  endif()
endforeach()
file(GLOB COSMOS_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cosmos_planner ${COSMOS_PLANNER_SOURCES})
target_include_directories(cosmos_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(cosmos_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cosmos_planner PUBLIC cosmos_collision PRIVATE ${COSMOS_OMPL_LIBRARIES})
# The sphere model's loops are `#pragma omp simd` (planner/sphere_model.hpp): vectorised without
# the OpenMP runtime where the compiler has -fopenmp-simd, scalar elsewhere. No -march: baseline
# x86-64 (SSE2) or aarch64. Its comparisons and square roots become vector instructions only when
# they may not trap or set errno (neither is read; the values are IEEE's either way).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-fopenmp-simd COSMOS_HAVE_OPENMP_SIMD)
if(COSMOS_HAVE_OPENMP_SIMD)
  set_source_files_properties(sphere_model.cpp PROPERTIES COMPILE_OPTIONS
                              "-fopenmp-simd;-fno-trapping-math;-fno-math-errno")
endif()
