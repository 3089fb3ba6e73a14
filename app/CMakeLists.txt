find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(cosmos_app
  atomic_file.cpp
  batch.cpp
  batch_command.cpp
  benchmark_command.cpp
  compare_command.cpp
  constrained_command.cpp
  dynamics_command.cpp
  episode.cpp
  identify_command.cpp
  identify_log.cpp
  parallel.cpp
  posture_gains.cpp
  run_command.cpp
  run_file.cpp
  tracking.cpp
  world.cpp
  world_constraints.cpp
  world_contact.cpp
  world_node.cpp
  world_tasks.cpp
  world_yaml.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(cosmos_app PUBLIC cosmos_core cosmos_collision cosmos_fields cosmos_planner
                                         nlohmann_json::nlohmann_json Threads::Threads)
# yaml-cpp stays inside app/world_node.cpp.
target_link_libraries(cosmos_app PRIVATE yaml-cpp)

add_executable(cosmos main.cpp)
target_link_libraries(cosmos PRIVATE cosmos_app CLI11::CLI11)
target_compile_definitions(cosmos PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")

# The replay page (replay.cpp, and the embedded page when Node.js and npm are found).
include(replay_page/replay_page.cmake)
# The occupancy-map generator (worlds/maps/README.md): collision only.
add_executable(cosmos-make-map make_map_main.cpp)
target_link_libraries(cosmos-make-map PRIVATE cosmos_collision)
