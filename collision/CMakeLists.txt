# cosmos_collision: link geometry, obstacles and proximity queries. FCL, assimp, OctoMap and
# dynamicEDT3D stay private.
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
file(GLOB COSMOS_COLLISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cosmos_collision ${COSMOS_COLLISION_SOURCES})
target_include_directories(cosmos_collision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cosmos_collision PUBLIC cosmos_core
                      PRIVATE fcl urdfdom::urdfdom_model assimp::assimp octomap octomath dynamicedt3d)
