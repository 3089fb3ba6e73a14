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
