find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(cosmos_app
  world/world.cpp
  world/world_checks.cpp
  world/world_constraints.cpp
  world/world_contact.cpp
  world/world_node.cpp
  world/world_robot.cpp
  world/world_scene.cpp
  world/world_tasks.cpp
  world/world_yaml.cpp
  run/episode.cpp
  run/episode_build.cpp
  run/episode_contact.cpp
  run/evaluation.cpp
  run/goal_driver.cpp
  run/recording.cpp
  run/posture_gains.cpp
  run/tracking.cpp
  output/atomic_file.cpp
  output/json_file.cpp
  output/replay_scene.cpp
  output/replay_physics.cpp
  output/run_file.cpp
  output/run_file_physics.cpp
  commands/batch.cpp
  commands/batch_command.cpp
  commands/benchmark_command.cpp
  commands/compare_command.cpp
  commands/constrained_command.cpp
  commands/constrained_replay.cpp
  commands/dynamics_command.cpp
  commands/identify_command.cpp
  commands/identify_log.cpp
  commands/mbm_files.cpp
  commands/parallel.cpp
  commands/run_command.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(cosmos_app PUBLIC cosmos_core cosmos_collision cosmos_fields cosmos_planner
                                         nlohmann_json::nlohmann_json Threads::Threads)
# yaml-cpp stays inside app/world/world_node.cpp.
target_link_libraries(cosmos_app PRIVATE yaml-cpp)

add_executable(cosmos commands/main.cpp)
target_link_libraries(cosmos PRIVATE cosmos_app CLI11::CLI11)
target_compile_definitions(cosmos PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")

# The replay page (output/replay.cpp, and the embedded page when Node.js and npm are found).
include(output/replay_page/replay_page.cmake)
# The occupancy-map generator (worlds/maps/README.md): collision only.
add_executable(cosmos-make-map commands/make_map_main.cpp)
target_link_libraries(cosmos-make-map PRIVATE cosmos_collision)
