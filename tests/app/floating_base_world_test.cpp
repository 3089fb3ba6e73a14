// The free-floating keys of world files (app/world/world_tasks.hpp): robot.base's type, its default
// from the URDF, its errors at file:line:column, and the plant's base in a run (no base wrench when
// free-floating, the momentum conserved with zero gravity).
#include <gtest/gtest.h>

#include <string>

#include "allocation_counter.hpp"
#include "app/run/episode.hpp"
#include "app/world/world.hpp"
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

// worlds/space_grasp.yaml (abiko §VII): on three seeds the hand ends on its grasp pose beside the
// target, the head and the base hold their orientations, the base gets no wrench, the field acts.
TEST(FloatingBaseWorld, SpaceGraspHoldsHeadAndBaseWithoutBaseWrench) {
  const WorldSpec world = loadWorld(std::string(COSMOS_WORLDS_DIR) + "/space_grasp.yaml");
  const GoalSpec& goal = world.goals.front();
  for (const std::uint64_t seed : {0, 1, 2}) {
    EpisodeOptions options;
    options.record = true;
    const EpisodeResult r = runEpisode(world, seed, options);
    EXPECT_TRUE(r.success) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0);
    EXPECT_EQ(r.maxBaseWrench, 0.0);  // free-floating: the plant applies none
    EXPECT_LT(r.minClearance, r.clearanceRange) << "FIRAS never acted";
    ASSERT_EQ(r.heldTasks.size(), 2u);
    EXPECT_LT(r.heldTasks[0].orientation, 1e-3);  // head
    EXPECT_LT(r.heldTasks[1].orientation, 1e-3);  // base
    // The hand at the end of the run (it stays after reaching: stop_at_goal false).
    const Recording& rec = r.recording;
    ASSERT_GT(rec.samples(), 0);
    const std::size_t last = 7 * static_cast<std::size_t>(rec.samples() - 1);
    const Vector3 p(rec.hand[last], rec.hand[last + 1], rec.hand[last + 2]);
    const Eigen::Quaterniond o(rec.hand[last + 3], rec.hand[last + 4], rec.hand[last + 5],
                               rec.hand[last + 6]);
    EXPECT_LT((p - goal.position).norm(), 5e-3);
    EXPECT_LT(o.angularDistance(*goal.orientation), 0.02);
  }
}

// The servo step of a floating-base world with tasks (the multi-point law, the base and held-task
// tracking) allocates nothing.
TEST(FloatingBaseWorld, SpaceGraspStepsAllocateNothing) {
  const WorldSpec world = loadWorld(std::string(COSMOS_WORLDS_DIR) + "/space_grasp.yaml");
  Episode episode(instantiateWorld(world, 0));
  long steps = 0;
  const long allocations = test::allocationsDuring([&] {
    while (episode.step() && steps < 500) ++steps;
  });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(steps, 500);
}

}  // namespace
}  // namespace cosmos
