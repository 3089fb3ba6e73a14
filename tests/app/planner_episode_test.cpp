// The planner in the closed loop (khatib §6): the local minimum of puma_trap is freed by planned
// intermediate goals, the planned route is collision-free when re-checked densely, the same seed
// gives the same plan, an obstacle that moves into the route makes the arm stall and replan from
// where it is, and joint-space goals are reached by the joint criterion.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "allocation_counter.hpp"
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "collision/collision_model.hpp"
#include "core/urdf.hpp"
#include "planner/planner.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::filesystem::path kWorlds = COSMOS_WORLDS_DIR;

WorldSpec world(const std::string& name) {
  return loadWorld((kWorlds / (name + ".yaml")).string());
}

int countEvents(const EpisodeResult& r, EventType type) {
  return static_cast<int>(std::count_if(r.events.begin(), r.events.end(),
                                        [type](const Event& e) { return e.type == type; }));
}

TEST(PlannerEpisode, TrapIsFreedByThePlannerAndStallsWithoutIt) {
  WorldSpec w = world("puma_trap_planner");
  ASSERT_EQ(w.planner.mode, PlannerMode::Auto);
  const EpisodeResult with = runEpisode(w, 0);
  EXPECT_TRUE(with.success) << (with.failures.empty() ? "" : with.failures.front());
  EXPECT_EQ(with.collisions, 0);
  ASSERT_GE(with.plans.size(), 1u);
  EXPECT_TRUE(with.plans.front().success);
  EXPECT_FALSE(with.plans.front().afterStall) << "auto: the straight route is blocked at once";
  EXPECT_EQ(countEvents(with, EventType::Plan), 1);
  EXPECT_GE(with.minClearance, 0.02);

  // Without the planner the arm stalls in front of the wall; with the PUMA's rotors it later
  // creeps round the wall's edge, past the 5 s of puma_trap.yaml.
  w.planner.mode = PlannerMode::Never;
  const EpisodeResult without = runEpisode(w, 0);
  EXPECT_GE(without.stalls, 1);
  EXPECT_TRUE(without.plans.empty());
  EXPECT_TRUE(without.timeToGoal < 0.0 || without.timeToGoal > 5.0) << without.timeToGoal;
  EXPECT_GT(without.timeToGoal < 0.0 ? 1e9 : without.timeToGoal, with.timeToGoal + 0.5);
}

// planner.waypoint_speed: the carrot slides along the same route; the trap is freed without
// contact and the ticks after the plan allocate nothing. (Not sooner here: 5.7 s against 4.9 s
// waypoint by waypoint, whose tolerance 0.2 rad above the 0.15 rad step already runs ahead, while
// the carrot keeps the hand's pose within v_max and w_max.)
TEST(PlannerEpisode, CarrotFollowsTheRouteWithoutAllocating) {
  WorldSpec w = world("puma_trap_planner");
  w.planner.waypointSpeed = 2.0;
  Episode episode(instantiateWorld(w, 0));
  for (int k = 0; k < 10; ++k) episode.step();  // the plan, at the first tick
  const long allocations = test::allocationsDuring([&] {
    while (episode.step()) {
    }
  });
  const EpisodeResult carrot = episode.result();
  EXPECT_TRUE(carrot.success) << (carrot.failures.empty() ? "" : carrot.failures.front());
  EXPECT_EQ(carrot.collisions, 0);
  ASSERT_EQ(carrot.plans.size(), 1u);
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(carrot.minClearance, 0.02);
}

// No route found (a 1e-9 s time limit) to a joint goal far from the start: with the carrot the
// arm slides along the straight joint segment and reaches the goal without contact; without it
// the posture is pulled across the whole way at once and the Panda touches itself.
TEST(PlannerEpisode, WithoutARouteTheCarrotSlidesAlongTheStraightSegment) {
  test::TempDir tmp;
  const auto run = [&](const char* speed) {
    return runEpisode(
        loadWorld(tmp.write("no_route.yaml",
                            "robot:\n  urdf: " + (kWorlds / "robots/panda_hand.urdf").string() +
                                "\n  frame: panda_hand_tcp\n"
                                "  q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
                                "simulation: {duration: 15}\ncontroller: {task: pose}\n"
                                "fields: {w_max: 1}\n"
                                "goals: [{joints: [2.0, 0.3, 0.5, -1.5, 0.5, 2.0, 0.0]}]\n"
                                "planner: {enabled: always, time_limit: 1.0e-9, waypoint_step: "
                                "0.1, waypoint_tolerance: 0.2, waypoint_speed: " +
                                std::string(speed) + "}\n")),
        0);
  };
  const EpisodeResult carrot = run("2");
  ASSERT_EQ(carrot.plans.size(), 1u);
  EXPECT_FALSE(carrot.plans.front().success);
  EXPECT_TRUE(carrot.success) << (carrot.failures.empty() ? "" : carrot.failures.front());
  EXPECT_EQ(carrot.collisions, 0);
  const EpisodeResult direct = run("0");
  EXPECT_GT(direct.collisions, 0);
}

// A route of 15 waypoints 0.1 rad apart (the straight joint segment of a 1.5 rad turn, planned
// among no obstacles): the carrot moves along it at ≤ half the joint velocity limits (1.09 rad/s
// for joint 1: 1.38 s) and the hand at ≤ 2 v_max, 2 w_max, and arrives in under 1.5 s more
// (braking, settling, the 0.2 s hold); waypoint by waypoint the arm slows down at each one and
// takes more than 1.5 times as long (1.42 s against 2.33 s).
TEST(PlannerEpisode, CarrotFinishesAMultiWaypointRouteFasterThanWaypointByWaypoint) {
  test::TempDir tmp;
  const auto run = [&](const char* speed) {
    return runEpisode(
        loadWorld(tmp.write(std::string("turn_") + speed + ".yaml",
                            "robot:\n  urdf: " + (kWorlds / "robots/panda_hand.urdf").string() +
                                "\n  frame: panda_hand_tcp\n"
                                "  q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]\n"
                                "simulation: {duration: 15}\ncontroller: {task: pose}\n"
                                "fields: {w_max: 1}\n"
                                "goals: [{joints: [1.5, -0.5, 0.3, -2.0, 0.3, 1.8, 0.5], "
                                "joint_tolerance: 0.05, dwell: 0.2}]\n"
                                "planner: {enabled: always, waypoint_step: 0.1, "
                                "waypoint_tolerance: 0.2, waypoint_speed: " +
                                std::string(speed) + "}\n")),
        0);
  };
  const EpisodeResult carrot = run("2");
  ASSERT_EQ(carrot.plans.size(), 1u);
  EXPECT_EQ(carrot.plans.front().waypoints.size(), 15u);
  EXPECT_TRUE(carrot.success) << (carrot.failures.empty() ? "" : carrot.failures.front());
  EXPECT_EQ(carrot.collisions, 0);
  EXPECT_GT(carrot.timeToGoal, 1.38);
  EXPECT_LT(carrot.timeToGoal, 1.38 + 1.5);
  const EpisodeResult waypoints = run("0");
  EXPECT_TRUE(waypoints.success) << (waypoints.failures.empty() ? "" : waypoints.failures.front());
  EXPECT_GT(waypoints.timeToGoal, 1.5 * carrot.timeToGoal)
      << carrot.timeToGoal << " s with the carrot";
}

TEST(PlannerEpisode, PlannedRouteIsCollisionFreeWhenRecheckedDensely) {
  const WorldSpec w = instantiateWorld(world("puma_trap_planner"), 0);
  const EpisodeResult r = runEpisode(w, 0);
  ASSERT_GE(r.plans.size(), 1u);
  const PlanRecord& plan = r.plans.front();
  ASSERT_TRUE(plan.success);
  Model model = loadUrdf(w.robot.urdf);
  placeRobotBase(model, w.robot.base);
  CollisionOptions collision;
  collision.disabledLinkPairs = w.fields.disabledPairs;
  CollisionModel cmodel = loadCollisionModel(model, w.robot.urdf, collision);
  for (const ObstacleSpec& o : w.obstacles) cmodel.addObstacle(o.name, o.shape, o.pose, o.motion);
  // No contact anywhere on the route, checked at 1/640 rad (the planner verified its clearance
  // at 1/320 rad near obstacles).
  PlannerOptions contact = w.planner.options;
  contact.clearance = 0.0;
  JointSpacePlanner checker(model, cmodel, contact);
  VectorX from = w.robot.q0;
  for (const VectorX& to : plan.waypoints) {
    EXPECT_TRUE(checker.checkMotion(from, to, plan.time, 1.0 / 640.0))
        << "segment to " << to.transpose();
    from = to;
  }
}

TEST(PlannerEpisode, SameSeedSamePlan) {
  const WorldSpec w = world("puma_trap_planner");
  const EpisodeResult a = runEpisode(w, 3);
  const EpisodeResult b = runEpisode(w, 3);
  ASSERT_EQ(a.plans.size(), b.plans.size());
  ASSERT_GE(a.plans.size(), 1u);
  for (std::size_t k = 0; k < a.plans.size(); ++k) {
    ASSERT_EQ(a.plans[k].waypoints.size(), b.plans[k].waypoints.size());
    for (std::size_t j = 0; j < a.plans[k].waypoints.size(); ++j)
      EXPECT_EQ(a.plans[k].waypoints[j], b.plans[k].waypoints[j]);
  }
  EXPECT_EQ(a.timeToGoal, b.timeToGoal);
}

TEST(PlannerEpisode, ObstacleMovingIntoTheRouteTriggersAReplan) {
  // The route of the first run, then the same world with a ball that moves onto the hand's route
  // (at its middle waypoint) before the arm gets there: the field holds the arm off the ball, the
  // arm stalls, and the planner finds a new route from where it stopped.
  // Seed 1: on seed 0 the arm stalls through all three replans next to the ball (replanning
  // from a stall frees it on three of the seeds 0-3; see planner/README.md).
  constexpr std::uint64_t kSeed = 1;
  WorldSpec w = world("puma_trap_planner");
  const EpisodeResult first = runEpisode(w, kSeed);
  ASSERT_TRUE(first.success);
  const PlanRecord& plan = first.plans.front();
  ASSERT_GE(plan.positions.size(), 3u);
  const Vector3 onRoute = plan.positions[plan.positions.size() / 2];
  ObstacleSpec ball;
  ball.name = "intruder";
  ball.shape = Shape::sphere(0.06);
  ball.pose.p = onRoute + Vector3(0.0, 0.0, 0.8);  // far above the arm
  ball.motion.type = MotionType::Waypoints;
  ball.motion.waypoints = {{0.0, ball.pose.p}, {0.4, onRoute}};
  w.obstacles.push_back(ball);
  const EpisodeResult r = runEpisode(w, kSeed);
  EXPECT_GE(countEvents(r, EventType::Stall), 1);
  EXPECT_GE(r.replans, 1);
  EXPECT_GE(countEvents(r, EventType::Replan), 1);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.collisions, 0);
}

// The PUMA's base stands on puma_box's floor (touching it) and link 1 turns about its normal:
// with a plan for every goal, the planner's start check leaves those pairs out as the episode
// does (every plan failed with "invalid start: base_link_collision_0 within 0 m of obstacle
// 'floor'"), and the arm reaches both goals around the box without a contact (the routes pass
// closer to the box than the 2 cm the field alone keeps: that criterion is not asked here).
TEST(PlannerEpisode, PumaOnAFloorPlansEveryGoal) {
  WorldSpec w = world("puma_box");
  ASSERT_TRUE(std::any_of(w.obstacles.begin(), w.obstacles.end(), [](const ObstacleSpec& o) {
    return o.shape.type == ShapeType::HalfSpace && o.pose.p.z() == 0.0;
  }));
  w.planner.mode = PlannerMode::Always;
  const EpisodeResult r = runEpisode(w, 0);
  EXPECT_EQ(r.reached, 2);
  EXPECT_EQ(r.collisions, 0);
  EXPECT_GT(r.minClearance, 0.0);
  ASSERT_EQ(r.plans.size(), 2u);
  for (const PlanRecord& plan : r.plans) EXPECT_TRUE(plan.success) << plan.status;
}

// The Panda on a floor at z = 0 (its link 1 6 cm into it, turning about the normal): every goal
// planned and reached without a contact (worlds/panda_floor.yaml).
TEST(PlannerEpisode, PandaOnAFloorPlansEveryGoal) {
  const WorldSpec w = world("panda_floor");
  ASSERT_EQ(w.planner.mode, PlannerMode::Always);
  const EpisodeResult r = runEpisode(w, 0);
  EXPECT_TRUE(r.success) << (r.failures.empty() ? "" : r.failures.front());
  EXPECT_EQ(r.reached, 2);
  EXPECT_EQ(r.collisions, 0);
  ASSERT_EQ(r.plans.size(), 2u);
  for (const PlanRecord& plan : r.plans) EXPECT_TRUE(plan.success) << plan.status;
}

TEST(PlannerEpisode, RunFileAndReplayCarryTheIntermediateGoals) {
  EpisodeOptions options;
  options.record = true;
  Episode episode(instantiateWorld(world("puma_trap_planner"), 0), options);
  const EpisodeResult r = episode.run();
  ASSERT_EQ(r.plans.size(), 1u);
  const nlohmann::json doc = runDocument(episode, r);
  ASSERT_EQ(doc["plans"].size(), 1u);
  const std::size_t waypoints = r.plans[0].waypoints.size();
  EXPECT_EQ(doc["plans"][0]["waypoints"].size(), waypoints);
  EXPECT_EQ(doc["summary"]["plans"], 1);
  const ReplayScene scene = replaySceneOfRun(doc, "run.json");
  ASSERT_EQ(scene.goals.size(), 1 + waypoints);
  EXPECT_FALSE(scene.goals[0].intermediate);
  EXPECT_TRUE(scene.goals.back().intermediate);
  // The samples follow the waypoints in order, then the goal is held.
  int last = -1;
  for (std::size_t k = 0; k < scene.activeGoal.size(); ++k) {
    const int g = scene.activeGoal[k];
    if (g >= 1) {
      EXPECT_GE(g, last) << "tick " << k;
      last = g;
    }
  }
  EXPECT_EQ(last, static_cast<int>(waypoints));
}

}  // namespace
}  // namespace cosmos
