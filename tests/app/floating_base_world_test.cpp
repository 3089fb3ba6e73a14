// The free-floating keys of world files (app/world/world_tasks.hpp): robot.base's type, its default
// from the URDF, its errors at file:line:column, and the plant's base in a run (no base wrench when
// free-floating, the momentum conserved with zero gravity).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "app/output/replay.hpp"
#include "app/output/run_file.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
#include "app/world/world_yaml.hpp"
#include "collision/obstacle_motion.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobots = COSMOS_ROBOTS_DIR;

// The space robot in zero gravity, its right hand sent 2 cm from where it starts. `base` is the
// robot.base line (empty: absent).
std::string spaceWorld(const std::string& base) {
  Model model = loadUrdf(kRobots + "/space_robot.urdf");
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  const Vector3 p = framePlacement(model, data, model.frameIndex("right_hand")).p;
  return "robot:\n"
         "  urdf: " +
         kRobots + "/space_robot.urdf\n  frame: right_hand\n" + base +
         "simulation:\n"
         "  duration: 0.3\n"
         "  gravity: [0, 0, 0]\n"
         "  integrator: rk4\n"
         "goals:\n"
         "  - position: [" +
         std::to_string(p.x() + 0.02) + ", " + std::to_string(p.y()) + ", " +
         std::to_string(p.z()) + "]\n";
}

std::string firstProblem(const std::string& path) {
  try {
    loadWorld(path);
  } catch (const WorldError& e) {
    return e.problems().front().format();
  }
  return "loaded";
}

TEST(FloatingBaseWorld, BaseTypeDefaultsFromTheUrdf) {
  test::TempDir tmp;
  EXPECT_EQ(loadWorld(tmp.write("s.yaml", spaceWorld(""))).robot.baseMode, BaseMode::FreeFloating);
  EXPECT_EQ(loadWorld(tmp.write("f.yaml", spaceWorld("  base: free_flying\n"))).robot.baseMode,
            BaseMode::FreeFlying);
  const WorldSpec placed = loadWorld(
      tmp.write("p.yaml", spaceWorld("  base: {position: [0, 0, 1], type: free_flying}\n")));
  EXPECT_EQ(placed.robot.baseMode, BaseMode::FreeFlying);
  EXPECT_DOUBLE_EQ(placed.robot.base.p.z(), 1.0);
  const std::string puma = "robot:\n  urdf: " + kRobots +
                           "/puma560.urdf\nsimulation:\n  duration: 1\n"
                           "goals:\n  - position: [0.5, 0.3, 0.6]\n";
  EXPECT_EQ(loadWorld(tmp.write("puma.yaml", puma)).robot.baseMode, BaseMode::Fixed);
}

TEST(FloatingBaseWorld, BaseTypeErrorsNameTheFileLineAndColumn) {
  test::TempDir tmp;
  const std::string puma = "robot:\n  urdf: " + kRobots + "/puma560.urdf\n";
  const std::string rest = "simulation:\n  duration: 1\ngoals:\n  - position: [0.5, 0.3, 0.6]\n";
  const std::string free = tmp.write("free.yaml", puma + "  base: free_floating\n" + rest);
  EXPECT_EQ(firstProblem(free), free +
                                    ":3:9: robot.base: free_floating needs a floating root joint, "
                                    "and the URDF has none (give its root link a <joint "
                                    "type=\"floating\"> from `world`, or use fixed)");
  const std::string odd = tmp.write("odd.yaml", puma + "  base: {type: hovering}\n" + rest);
  EXPECT_EQ(firstProblem(odd),
            odd +
                ":3:16: robot.base.type: expected free_floating, free_flying or fixed, got "
                "'hovering'");
  const std::string fixed = tmp.write("fixed.yaml", spaceWorld("  base: fixed\n"));
  EXPECT_EQ(firstProblem(fixed), fixed +
                                     ":4:9: robot.base: fixed, but the URDF's root joint "
                                     "'base_joint' is floating (use free_floating or "
                                     "free_flying, or make the joint fixed in the URDF)");
}

TEST(FloatingBaseWorld, FreeFloatingPlantAppliesNoBaseWrenchAndKeepsTheMomentum) {
  test::TempDir tmp;
  const EpisodeResult floating = runEpisode(loadWorld(tmp.write("s.yaml", spaceWorld(""))), 0);
  ASSERT_FALSE(floating.diverged);
  EXPECT_EQ(floating.baseMode, BaseMode::FreeFloating);
  EXPECT_EQ(floating.maxBaseWrench, 0.0);  // the base's actuator is off: exactly zero
  // Zero gravity, no external force: round-off drift of RK4 over 0.3 s from rest.
  EXPECT_LT(floating.linearMomentumDrift, 1e-9);
  EXPECT_LT(floating.angularMomentumDrift, 1e-9);
  // With thrusters the same command reaches the base.
  const EpisodeResult flying =
      runEpisode(loadWorld(tmp.write("f.yaml", spaceWorld("  base: free_flying\n"))), 0);
  ASSERT_FALSE(flying.diverged);
  EXPECT_GT(flying.maxBaseWrench, 0.0);
}

// The §VII tasks: the right hand follows the goals, the head and the base hold their orientations.
const std::string kTasks =
    "tasks:\n"
    "  - {frame: right_hand, type: position}\n"
    "  - {frame: head, type: orientation, hold: true}\n"
    "  - {frame: base, type: orientation, hold: true}\n";

TEST(FloatingBaseWorld, TasksAreReadInOrder) {
  test::TempDir tmp;
  const WorldSpec w = loadWorld(tmp.write("t.yaml", spaceWorld("") + kTasks));
  ASSERT_EQ(w.tasks.size(), 3u);
  EXPECT_EQ(w.tasks[0].frame, "right_hand");
  EXPECT_EQ(w.tasks[0].type, TaskType::Position);
  EXPECT_FALSE(w.tasks[0].hold);
  EXPECT_EQ(w.tasks[1].type, TaskType::Orientation);
  EXPECT_TRUE(w.tasks[2].hold);
}

TEST(FloatingBaseWorld, TaskErrorsNameTheFileLineAndColumn) {
  test::TempDir tmp;
  // Lines: robot (1-3), simulation (4-7), goals (8-9), tasks (10-).
  const std::string frame =
      tmp.write("frame.yaml", spaceWorld("") + "tasks:\n  - {frame: left_foot, hold: true}\n");
  EXPECT_EQ(firstProblem(frame),
            frame + ":11:13: tasks[0].frame: no link or frame 'left_foot' in the URDF");
  // The PUMA's 6 DOF cannot take a pose and a position: 9 rows.
  const std::string puma = "robot:\n  urdf: " + kRobots +
                           "/puma560.urdf\nsimulation:\n  duration: 1\n"
                           "goals:\n  - position: [0.5, 0.3, 0.6]\n"
                           "tasks:\n"
                           "  - {frame: flange, type: position}\n"
                           "  - {frame: link3, type: pose, hold: true}\n"
                           "  - {frame: link2, type: orientation, hold: true}\n";
  const std::string rows = tmp.write("rows.yaml", puma);
  EXPECT_EQ(firstProblem(rows),
            rows + ":8:3: tasks: 12 task rows, more than the robot's 6 actuated DOF");
  // Free-floating: the space robot's 18 joints, not its 24 DOF.
  std::string many = "tasks:\n  - {frame: right_hand, type: position}\n";
  for (const char* f : {"head", "base", "left_hand"}) {
    many += std::string("  - {frame: ") + f + ", hold: true}\n";
  }
  const std::string floating = tmp.write("many.yaml", spaceWorld("") + many);
  EXPECT_EQ(firstProblem(floating), floating +
                                        ":11:3: tasks: 21 task rows, more than the robot's 18 "
                                        "actuated DOF (the base is free-floating)");
  const std::string follow =
      tmp.write("follow.yaml", spaceWorld("") + "tasks:\n  - {frame: head, type: orientation}\n");
  EXPECT_EQ(firstProblem(follow), follow +
                                      ":11:5: tasks[0]: follows the goals, but its frame 'head' "
                                      "is not robot.frame 'right_hand' (give it hold: true, or "
                                      "make it robot.frame)");
  const std::string oriented =
      tmp.write("oriented.yaml", spaceWorld("") + "tasks:\n  - {frame: right_hand}\n");
  EXPECT_EQ(firstProblem(oriented),
            oriented + ":11:5: tasks[0]: has orientation rows, so every goal needs an orientation");
}

TEST(FloatingBaseWorld, HandFollowsItsGoalWhileHeadAndBaseHold) {
  test::TempDir tmp;
  WorldSpec w = loadWorld(tmp.write("t.yaml", spaceWorld("") + kTasks));
  w.simulation.duration = 3.0;
  const EpisodeResult r = runEpisode(w, 0);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.controller, "multi_point");
  EXPECT_EQ(r.reached, 1);
  EXPECT_EQ(r.maxBaseWrench, 0.0);
  ASSERT_EQ(r.heldTasks.size(), 2u);
  EXPECT_EQ(r.heldTasks[0].frame, "head");
  // Decoupled points: the held orientations see only the 1 ms servo's zero-order hold.
  EXPECT_LT(r.heldTasks[0].orientation, 1e-3);
  EXPECT_LT(r.heldTasks[1].orientation, 1e-3);
}

// worlds/space_grasp.yaml (abiko §VII, Fig. 3): on three seeds the hand goes through wait,
// approach and grasp and ends on the grasp frame of the drifting, tumbling target, the head and the
// base hold their orientations, the base gets no wrench, FIRAS (self pairs on) acts.
TEST(FloatingBaseWorld, SpaceGraspFollowsTheTumblingTargetWhileHeadAndBaseHold) {
  const WorldSpec world = loadWorld(std::string(COSMOS_WORLDS_DIR) + "/space_grasp.yaml");
  ASSERT_EQ(world.goals.size(), 3u);
  const GoalSpec& grasp = world.goals[2];
  ASSERT_EQ(grasp.attachObstacle, 0);
  const ObstacleSpec& target = world.obstacles[0];
  ASSERT_FALSE(target.motion.angularVelocity.isZero());
  for (const std::uint64_t seed : {0, 1, 2}) {
    EpisodeOptions options;
    options.record = true;
    const EpisodeResult r = runEpisode(world, seed, options);
    EXPECT_TRUE(r.success) << "seed " << seed;
    EXPECT_EQ(r.reached, 3);  // wait, approach, grasp
    EXPECT_EQ(r.collisions, 0);
    EXPECT_EQ(r.maxBaseWrench, 0.0);  // free-floating: the plant applies none
    EXPECT_LT(r.minClearance, r.clearanceRange) << "FIRAS never acted";
    EXPECT_GT(r.selfRange, 0.0);  // the self pairs are on
    ASSERT_EQ(r.heldTasks.size(), 2u);
    EXPECT_LT(r.heldTasks[0].orientation, 1e-3);  // head
    EXPECT_LT(r.heldTasks[1].orientation, 1e-3);  // base
    // The hand at the end of the run (it keeps hold of the grasp frame after reaching it) against
    // the grasp frame where the target is then.
    const Recording& rec = r.recording;
    ASSERT_GT(rec.samples(), 0);
    const std::size_t k = static_cast<std::size_t>(rec.samples() - 1);
    const SE3 X = obstaclePoseAt(target.pose, target.motion, rec.t[k]) * grasp.offset;
    const Vector3 p(rec.hand[7 * k], rec.hand[7 * k + 1], rec.hand[7 * k + 2]);
    const Eigen::Quaterniond o(rec.hand[7 * k + 3], rec.hand[7 * k + 4], rec.hand[7 * k + 5],
                               rec.hand[7 * k + 6]);
    EXPECT_GT((X.p - grasp.position).norm(), 0.01);  // the grasp frame moved
    EXPECT_LT((p - X.p).norm(), 5e-3);
    EXPECT_LT(o.angularDistance(Eigen::Quaterniond(X.R)), 0.02);
  }
}

// `attach:` goals (worlds/SCHEMA.md "goals"): their pose is read in the obstacle's frame and placed
// at its pose; a name that is no obstacle is a problem at the attach value; the writer refuses
// them.
TEST(FloatingBaseWorld, AttachedGoalsAreReadInTheirObstaclesFrame) {
  test::TempDir tmp;
  const std::string base = "robot:\n  urdf: " + kRobots +
                           "/puma560.urdf\nsimulation:\n  duration: 1\n"
                           "obstacles:\n"
                           "  ball: {type: sphere, radius: 0.05, position: [0.5, 0.3, 0.6], "
                           "rpy: [0, 0, 1.5707963267948966]}\n";
  const WorldSpec w =
      loadWorld(tmp.write("a.yaml", base + "goals:\n  - {attach: ball, position: [0.1, 0, 0]}\n"));
  ASSERT_EQ(w.goals[0].attachObstacle, 0);
  EXPECT_LT((w.goals[0].offset.p - Vector3(0.1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((w.goals[0].position - Vector3(0.5, 0.4, 0.6)).norm(), 1e-12);  // yawed 90°
  const std::string typo =
      tmp.write("t.yaml", base + "goals:\n  - {attach: bal, position: [0.1, 0, 0]}\n");
  EXPECT_EQ(firstProblem(typo),
            typo + ":8:14: goals[0].attach: no obstacle 'bal' (did you mean 'ball'?)");
  EXPECT_THROW(worldYaml(w), LoadError);
}

// A run file keeps the tumble: the replay scene read back from it turns the target as the run did.
TEST(FloatingBaseWorld, RunFileKeepsTheTargetsAngularVelocity) {
  WorldSpec world = loadWorld(std::string(COSMOS_WORLDS_DIR) + "/space_grasp.yaml");
  world.simulation.duration = 0.1;
  EpisodeOptions options;
  options.record = true;
  Episode episode(instantiateWorld(world, 0), options);
  const EpisodeResult result = episode.run();
  const ReplayScene scene = replaySceneOfRun(runDocument(episode, result), "space_grasp.json");
  const ObstacleSpec& target = world.obstacles[0];
  ASSERT_EQ(scene.obstacles[0].poses.size(), scene.times.size());
  const std::size_t k = scene.times.size() - 1;
  const std::array<double, 4>& o = scene.obstacles[0].poses[k].orientation;
  const Eigen::Quaterniond drawn(o[0], o[1], o[2], o[3]);
  const SE3 X = obstaclePoseAt(target.pose, target.motion, scene.times[k]);
  EXPECT_GT(Eigen::Quaterniond(X.R).angularDistance(Eigen::Quaterniond::Identity()), 1e-3);
  EXPECT_LT(drawn.angularDistance(Eigen::Quaterniond(X.R)), 1e-12);
}

// The grasp of space_grasp.yaml at the end of a recorded run: the hand's distance [m] and angle
// [rad] to the target's grasp frame, and how far the base moved [m].
struct GraspOutcome {
  double position = 0.0, orientation = 0.0, baseDrift = 0.0;
};

GraspOutcome graspOutcome(const WorldSpec& world, const Recording& rec) {
  const GoalSpec& grasp = world.goals.back();
  const ObstacleSpec& target = world.obstacles[static_cast<std::size_t>(grasp.attachObstacle)];
  const std::size_t k = static_cast<std::size_t>(rec.samples() - 1);
  const SE3 X = obstaclePoseAt(target.pose, target.motion, rec.t[k]) * grasp.offset;
  const Vector3 p(rec.hand[7 * k], rec.hand[7 * k + 1], rec.hand[7 * k + 2]);
  const Eigen::Quaterniond o(rec.hand[7 * k + 3], rec.hand[7 * k + 4], rec.hand[7 * k + 5],
                             rec.hand[7 * k + 6]);
  const std::size_t nq = static_cast<std::size_t>(rec.nq);
  const Vector3 base0(rec.q[0], rec.q[1], rec.q[2]);
  const Vector3 base(rec.q[nq * k], rec.q[nq * k + 1], rec.q[nq * k + 2]);
  return {(p - X.p).norm(), o.angularDistance(Eigen::Quaterniond(X.R)), (base - base0).norm()};
}

// The comparison of worlds/README.md: space_grasp free-floating with a perfect model, with
// thrusters (space_grasp_thrusters.yaml) and with a 20 % model error
// (space_grasp_model_error.yaml), seed 0. Every variant grasps; only the free-floating ones keep
// the momentum and get no base wrench.
TEST(FloatingBaseWorld, SpaceGraspWithThrustersAndWithAModelError) {
  const std::string dir = COSMOS_WORLDS_DIR;
  EpisodeOptions options;
  options.record = true;
  std::vector<EpisodeResult> runs;
  std::vector<GraspOutcome> grasps;
  for (const char* name : {"space_grasp", "space_grasp_thrusters", "space_grasp_model_error"}) {
    const WorldSpec world = loadWorld(dir + "/" + name + ".yaml");
    runs.push_back(runEpisode(world, 0, options));
    grasps.push_back(graspOutcome(world, runs.back().recording));
    const EpisodeResult& r = runs.back();
    std::printf(
        "%s: grasp %.2e m %.2e rad, head %.2e rad, base %.2e rad, base moved %.4f m, momentum "
        "drift %.2e N·s %.2e N·m·s, base wrench %.3f, peak torque %.3f N·m (%s)\n",
        name, grasps.back().position, grasps.back().orientation, r.heldTasks[0].orientation,
        r.heldTasks[1].orientation, grasps.back().baseDrift, r.linearMomentumDrift,
        r.angularMomentumDrift, r.maxBaseWrench, r.peakTorque, r.peakTorqueJoint.c_str());
    EXPECT_TRUE(r.success) << name;
    EXPECT_LT(grasps.back().position, 5e-3) << name;
    EXPECT_LT(grasps.back().orientation, 0.02) << name;
  }
  const EpisodeResult &floating = runs[0], &thrusters = runs[1], &perturbed = runs[2];
  EXPECT_EQ(floating.maxBaseWrench, 0.0);
  EXPECT_EQ(perturbed.maxBaseWrench, 0.0);
  EXPECT_GT(thrusters.maxBaseWrench, 0.0);
  // RK4 round-off over 4 s, against the thrusters' impulse.
  EXPECT_LT(floating.linearMomentumDrift, 1e-8);
  EXPECT_LT(perturbed.linearMomentumDrift, 1e-8);
  EXPECT_GT(thrusters.linearMomentumDrift, 1e-3);
  // The 20 % error (seed 0) changes the held errors by a few per cent only (zero gravity: no
  // gravity model to get wrong; the feedback takes the rest): bound twice the perfect model's.
  EXPECT_LT(perturbed.heldTasks[0].orientation, 2e-3);
  EXPECT_LT(perturbed.heldTasks[1].orientation, 2e-3);
}

// The fields act through the tasks' null space (MultiPointLaw::addExtraTorque): a ball 3 cm from
// the left elbow pushes that arm with FIRAS (≈ 130 N at 3 cm, η = 0.005, ρ0 = 0.1 m) while the
// held head and base do not turn beyond 1e-3 rad.
TEST(FloatingBaseWorld, RepulsionOnAnArmDoesNotDisturbTheHeldHead) {
  Model model = loadUrdf(kRobots + "/space_robot.urdf");
  Data data(model);
  forwardKinematics(model, data, model.neutralConfiguration());
  // 12 cm from the axis of left_link4's 6 cm cylinder: 3 cm from its surface to the ball's.
  const Vector3 ball =
      framePlacement(model, data, model.frameIndex("left_link4")).actPoint(Vector3(0.12, 0, 0.1));
  test::TempDir tmp;
  const std::string world = spaceWorld("") + kTasks +
                            "fields: {rho0: 0.1}\n"
                            // the full ρ0 from the start (no goal-consistent range)
                            "planner: {enabled: never, goal_range_fraction: 0}\n"
                            "obstacles:\n"
                            "  ball:\n"
                            "    type: sphere\n"
                            "    radius: 0.03\n"
                            "    position: [" +
                            std::to_string(ball.x()) + ", " + std::to_string(ball.y()) + ", " +
                            std::to_string(ball.z()) + "]\n";
  const EpisodeResult r = runEpisode(loadWorld(tmp.write("ball.yaml", world)), 0);
  ASSERT_FALSE(r.diverged);
  EXPECT_EQ(r.clearanceObstacle, "ball");
  EXPECT_LT(r.minClearance, 0.035);  // the arm starts inside the ball's 10 cm range
  ASSERT_EQ(r.heldTasks.size(), 2u);
  // The held orientations see only the 1 ms servo's zero-order hold of the projected torque:
  // 7.5e-4 / 1.4e-4 rad measured, within the 1e-3 rad of the world without an obstacle; the same
  // torques added unprojected (Σ J_pᵀ F) turned them 6.0e-3 / 2.5e-3 rad.
  EXPECT_LT(r.heldTasks[0].orientation, 1e-3);  // head
  EXPECT_LT(r.heldTasks[1].orientation, 1e-3);  // base
}

// The servo step of a floating-base world with tasks (the multi-point law, the base and held-task
// tracking; the attached goals placed at the target's pose and held after the grasp) allocates
// nothing, over the whole 4 s run.
TEST(FloatingBaseWorld, SpaceGraspStepsAllocateNothing) {
  const WorldSpec world = loadWorld(std::string(COSMOS_WORLDS_DIR) + "/space_grasp.yaml");
  Episode episode(instantiateWorld(world, 0));
  long steps = 0;
  const long allocations = test::allocationsDuring([&] {
    while (episode.step()) ++steps;
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(steps, 4000);
}

}  // namespace
}  // namespace cosmos
