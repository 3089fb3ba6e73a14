# Tests: one GoogleTest executable per module, run by CTest. Benchmarks are built here too but never
# run by CTest: timing never decides a test.
set(COSMOS_ROBOTS_DIR "${PROJECT_SOURCE_DIR}/worlds/robots")
# The MotionBenchMaker problems (not in the repository): the planner's and the app's MBM tests.
set(COSMOS_MBM_DIR "${PROJECT_SOURCE_DIR}/../shared/benchmarks/mbm" CACHE PATH
    "MotionBenchMaker problems folder (index.json, FAMILY.json, validity.json)")

if(COSMOS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  # Every tests/core/*_test.cpp except the KDL cross-check below.
  file(GLOB COSMOS_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp)
  list(FILTER COSMOS_CORE_TESTS EXCLUDE REGEX "kdl_crosscheck_test")
  add_executable(test_core allocation_counter.cpp core/test_models.cpp ${COSMOS_CORE_TESTS})
  target_link_libraries(test_core PRIVATE cosmos_core GTest::gtest_main)
  target_include_directories(test_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_core PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                             COSMOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)

  # A cross-check against orocos KDL on the serial arms: test-only, never a runtime dependency.
  find_package(orocos_kdl QUIET)
  if(orocos_kdl_FOUND)
    add_executable(test_kdl core/kdl_crosscheck_test.cpp)
    target_include_directories(test_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(test_kdl PRIVATE cosmos_core ${orocos_kdl_LIBRARIES} GTest::gtest_main)
    target_compile_definitions(test_kdl PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
    gtest_discover_tests(test_kdl DISCOVERY_TIMEOUT 60)
  else()
    message(STATUS "orocos KDL not found: the KDL cross-check test is skipped")
  endif()

  file(GLOB COSMOS_COLLISION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/collision/*_test.cpp)
  # FCL and OctoMap directly too: the occupancy-map tests read maps back and try FCL's OcTree.
  find_package(fcl REQUIRED)
  find_package(octomap REQUIRED)
  add_executable(test_collision allocation_counter.cpp ${COSMOS_COLLISION_TESTS})
  target_link_libraries(test_collision PRIVATE cosmos_collision fcl octomap octomath
                                               GTest::gtest_main)
  target_include_directories(test_collision PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_collision PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                             COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                             COSMOS_MAKE_MAP="$<TARGET_FILE:cosmos-make-map>")
  add_dependencies(test_collision cosmos-make-map)
  gtest_discover_tests(test_collision DISCOVERY_TIMEOUT 60)

  file(GLOB COSMOS_FIELDS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fields/*_test.cpp)
  add_executable(test_fields allocation_counter.cpp ${COSMOS_FIELDS_TESTS})
  target_link_libraries(test_fields PRIVATE cosmos_fields GTest::gtest_main)
  target_include_directories(test_fields PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_fields PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  gtest_discover_tests(test_fields DISCOVERY_TIMEOUT 60)
  # The planner suite; its MotionBenchMaker test reads COSMOS_MBM_DIR (skipped when absent).
  file(GLOB COSMOS_PLANNER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/planner/*.cpp)
  add_executable(test_planner allocation_counter.cpp ${COSMOS_PLANNER_TESTS})
  target_link_libraries(test_planner PRIVATE cosmos_planner cosmos_app GTest::gtest_main)
  target_include_directories(test_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_planner PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                                  COSMOS_MBM_DIR="${COSMOS_MBM_DIR}")
  gtest_discover_tests(test_planner DISCOVERY_TIMEOUT 60)

  add_executable(test_app allocation_counter.cpp app/dynamics_command_test.cpp
                          app/compare_command_test.cpp app/world_test.cpp app/episode_test.cpp
                          app/run_command_test.cpp app/batch_test.cpp app/worlds_test.cpp
                          app/planner_episode_test.cpp app/atomic_file_test.cpp
                          app/world_yaml_test.cpp app/mbm_command_test.cpp
                          app/identify_command_test.cpp
                          app/constrained_command_test.cpp
                          app/contact_world_test.cpp app/wrist_singularity_test.cpp
                          app/floating_base_world_test.cpp app/constraint_world_test.cpp
                          app/kill_test.cpp app/json_input_test.cpp)
  target_link_libraries(test_app PRIVATE cosmos_app GTest::gtest_main)
  target_include_directories(test_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_app PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                               COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                                               COSMOS_EXE="$<TARGET_FILE:cosmos>"
                                               COSMOS_MBM_DIR="${COSMOS_MBM_DIR}")
  add_dependencies(test_app cosmos)
  gtest_discover_tests(test_app DISCOVERY_TIMEOUT 60)

  # The replay page: scene JSON and recording always; the written page only when it is embedded
  # (Node.js and npm at configure time); the browser test only when Chromium is found.
  find_package(PNG REQUIRED)
  find_program(COSMOS_CHROMIUM NAMES chromium chromium-browser)
  add_executable(test_replay allocation_counter.cpp app/replay_page_test.cpp
                           app/replay_run_test.cpp app/replay_physics_test.cpp)
  target_link_libraries(test_replay PRIVATE cosmos_app cosmos_fields PNG::PNG GTest::gtest_main)
  # An empty COSMOS_CHROMIUM (not found) makes the browser tests skip themselves.
  set(COSMOS_CHROMIUM_PATH "${COSMOS_CHROMIUM}")
  if(NOT COSMOS_CHROMIUM)
    set(COSMOS_CHROMIUM_PATH "")
  endif()
  target_compile_definitions(test_replay PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                                  COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds"
                                                  COSMOS_EXE="$<TARGET_FILE:cosmos>"
                                                  COSMOS_CHROMIUM="${COSMOS_CHROMIUM_PATH}")
  add_dependencies(test_replay cosmos)
  set(COSMOS_REPLAY_TESTS "*")
  if(NOT COSMOS_HAVE_REPLAY_PAGE)
    set(COSMOS_REPLAY_TESTS "-ReplayPage.*:ReplayBrowser.*:RunReplayPage.*:RunReplayBrowser.*")
  elseif(NOT COSMOS_CHROMIUM)
    set(COSMOS_REPLAY_TESTS "-ReplayBrowser.*:RunReplayBrowser.*")
    message(STATUS "Chromium not found: the replay page's browser test is not registered")
  endif()
  gtest_discover_tests(test_replay TEST_FILTER "${COSMOS_REPLAY_TESTS}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endif()

if(COSMOS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_core bench/bench_core.cpp)
  target_link_libraries(bench_core PRIVATE cosmos_core benchmark::benchmark)
  target_compile_definitions(bench_core PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_control bench/bench_control.cpp)
  target_link_libraries(bench_control PRIVATE cosmos_core benchmark::benchmark)
  target_compile_definitions(bench_control PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_collision bench/bench_collision.cpp)
  target_link_libraries(bench_collision PRIVATE cosmos_collision benchmark::benchmark)
  target_compile_definitions(bench_collision PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_fields bench/bench_fields.cpp)
  target_link_libraries(bench_fields PRIVATE cosmos_fields benchmark::benchmark)
  target_compile_definitions(bench_fields PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_collision_mesh bench/bench_collision_mesh.cpp)
  target_link_libraries(bench_collision_mesh PRIVATE cosmos_collision benchmark::benchmark)
  target_include_directories(bench_collision_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(bench_collision_mesh PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_planner bench/bench_planner.cpp)
  target_link_libraries(bench_planner PRIVATE cosmos_app benchmark::benchmark)
  target_compile_definitions(bench_planner PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                                   COSMOS_MBM_DIR="${COSMOS_MBM_DIR}")
  add_executable(bench_occupancy bench/bench_occupancy.cpp)
  target_link_libraries(bench_occupancy PRIVATE cosmos_collision benchmark::benchmark)
  target_compile_definitions(bench_occupancy PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                                     COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
  add_executable(bench_identify bench/bench_identify.cpp)
  target_link_libraries(bench_identify PRIVATE cosmos_core benchmark::benchmark)
  target_compile_definitions(bench_identify PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_abiko bench/bench_abiko.cpp core/test_models.cpp)
  target_link_libraries(bench_abiko PRIVATE cosmos_core benchmark::benchmark)
  target_include_directories(bench_abiko PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core)
  target_compile_definitions(bench_abiko PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_contact bench/bench_contact.cpp)
  target_link_libraries(bench_contact PRIVATE cosmos_core benchmark::benchmark)
  target_compile_definitions(bench_contact PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}")
  add_executable(bench_worlds bench/bench_worlds.cpp)
  target_link_libraries(bench_worlds PRIVATE cosmos_app benchmark::benchmark)
  target_compile_definitions(bench_worlds PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
endif()

# The planner's sphere model against the exact check, one configuration (planner/sphere_model.hpp).
if(COSMOS_BUILD_BENCHMARKS)
  add_executable(bench_check bench/bench_check.cpp)
  target_link_libraries(bench_check PRIVATE cosmos_app benchmark::benchmark)
  target_compile_definitions(bench_check PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                                                 COSMOS_MBM_DIR="${COSMOS_MBM_DIR}")
endif()

if(COSMOS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(COSMOS_BUILD_BENCHMARKS)
  add_executable(bench_soak bench/bench_soak.cpp)
  target_link_libraries(bench_soak PRIVATE cosmos_app benchmark::benchmark)
  target_compile_definitions(bench_soak PRIVATE COSMOS_ROBOTS_DIR="${COSMOS_ROBOTS_DIR}"
                             COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
endif()

# Loading a world of 10⁴ and 10⁵ primitive obstacles, stage by stage (issue 19).
if(COSMOS_BUILD_BENCHMARKS)
  find_package(yaml-cpp REQUIRED)  # its bare parse is a row: the floor of the world reader
  add_executable(bench_load bench/bench_load.cpp)
  target_link_libraries(bench_load PRIVATE cosmos_app yaml-cpp benchmark::benchmark)
  target_compile_definitions(bench_load PRIVATE COSMOS_WORLDS_DIR="${PROJECT_SOURCE_DIR}/worlds")
endif()
