# cosmos_collision: link geometry, obstacles and proximity queries. FCL and assimp stay private.
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
file(GLOB COSMOS_COLLISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cosmos_collision ${COSMOS_COLLISION_SOURCES})
target_include_directories(cosmos_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosmos_collision PUBLIC cosmos_core
                      PRIVATE fcl urdfdom::urdfdom_model assimp::assimp)
