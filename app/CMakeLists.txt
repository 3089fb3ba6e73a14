find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

add_library(cosmos_app
  atomic_file.cpp
  benchmark_command.cpp
  compare_command.cpp
  dynamics_command.cpp
  tracking.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(cosmos_app PUBLIC cosmos_core nlohmann_json::nlohmann_json Threads::Threads)
target_link_libraries(cosmos_app PUBLIC cosmos_planner)

add_executable(cosmos main.cpp)
target_link_libraries(cosmos PRIVATE cosmos_app CLI11::CLI11)
target_compile_definitions(cosmos PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")

# The replay page (replay.cpp, and the embedded page when Node.js and npm are found).
include(replay_page/replay_page.cmake)
# The occupancy-map generator (worlds/maps/README.md): collision only.
add_executable(cosmos-make-map make_map_main.cpp)
target_link_libraries(cosmos-make-map PRIVATE cosmos_collision)
