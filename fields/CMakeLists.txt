# cosmos_fields: potential fields on the proximity set (FIRAS, self-collision, joint limits).
file(GLOB COSMOS_FIELDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cosmos_fields ${COSMOS_FIELDS_SOURCES})
target_include_directories(cosmos_fields PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosmos_fields PUBLIC cosmos_core cosmos_collision)
