// The world writer: loadWorld(worldYaml(w)) gives back every field a MotionBenchMaker world uses
// (mbmProblemWorld, with options off their defaults), and a task-space goal; what it cannot write
// is refused, naming the element.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/commands/benchmark_command.hpp"
#include "app/world/world.hpp"
#include "app/world/world_yaml.hpp"
#include "core/error.hpp"
#include "temp_dir.hpp"

namespace cosmos {
namespace {

const std::string kRobot = std::string(COSMOS_ROBOTS_DIR) + "/panda_hand.urdf";

MbmProblem problem() {
  MbmProblem p;
  p.id = "mini/0001";
  p.family = "mini";
  p.start.resize(7);
  p.start << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  p.goal = p.start;
  p.goal[0] = 0.4;
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.7, Vector3(0.3, -0.2, 0.9).normalized()));
  p.obstacles = {
      {"post", Shape::box(0.05, 0.0625, 0.3), {turned.toRotationMatrix(), {0.0, -0.5, 0.3}}},
      {"can", Shape::cylinder(0.04, 0.2), {Matrix3::Identity(), {-0.4, 0.3, 0.2}}},
      {"ball", Shape::sphere(0.1 / 3.0), {Matrix3::Identity(), {0.42, 0.09, 0.5}}}};
  return p;
}

void expectSame(const SE3& a, const SE3& b, const std::string& what) {
  EXPECT_EQ(a.p, b.p) << what;
  // A rotation matrix read back from its quaternion: equal to within a rounding.
  EXPECT_LT((a.R - b.R).cwiseAbs().maxCoeff(), 1e-15) << what;
}

TEST(WorldYaml, MbmWorldRoundTrip) {
  test::TempDir tmp;
  MbmBenchmarkOptions options;
  options.duration = 12.5;
  options.planner.algorithm = "RRT";
  options.planner.timeLimit = 0.7;
  options.planner.resolution = 1.0 / 64.0;
  options.planner.verifyResolution = 0.0;
  options.planner.range = 0.3;
  options.planner.smooth = true;
  options.planner.seed = 7;
  options.closedLoopPlanner = PlannerMode::Auto;
  options.closedLoopClearance = 0.015;
  options.modelError = 0.1;
  options.payload = 3.0;
  options.payloadUnknown = true;
  const WorldSpec w = mbmProblemWorld(
      problem(), kRobot, {{"panda_link0", "panda_link2"}, {"panda_hand", "panda_link6"}}, options,
      "mini.json");
  const std::string file = tmp.write("mini_0001.yaml", worldYaml(w));
  const WorldSpec r = loadWorld(file);

  EXPECT_EQ(r.name, w.name);
  EXPECT_EQ(r.description, w.description);
  EXPECT_EQ(r.robot.urdf, std::filesystem::absolute(w.robot.urdf).string());
  EXPECT_EQ(r.robot.frame, w.robot.frame);
  expectSame(r.robot.base, w.robot.base, "base");
  EXPECT_EQ(r.robot.q0, w.robot.q0);
  EXPECT_EQ(r.robot.v0, w.robot.v0);
  EXPECT_EQ(r.robot.q0Range, w.robot.q0Range);
  EXPECT_EQ(r.robot.qLower, w.robot.qLower);
  EXPECT_EQ(r.robot.qUpper, w.robot.qUpper);
  EXPECT_EQ(r.robot.modelError, 0.1);
  ASSERT_TRUE(r.robot.payload.has_value());
  EXPECT_EQ(r.robot.payload->mass, 3.0);
  EXPECT_EQ(r.robot.payload->com, Vector3::Zero());
  EXPECT_FALSE(r.robot.payload->known);
  EXPECT_EQ(r.simulation.duration, w.simulation.duration);
  EXPECT_EQ(r.simulation.dt, w.simulation.dt);
  EXPECT_EQ(r.simulation.seed, w.simulation.seed);
  EXPECT_EQ(r.controller.law, w.controller.law);
  EXPECT_EQ(r.controller.task, w.controller.task);
  EXPECT_EQ(r.fields.vMax, w.fields.vMax);
  EXPECT_EQ(r.fields.wMax, w.fields.wMax);
  EXPECT_EQ(r.fields.disabledPairs, w.fields.disabledPairs);
  EXPECT_EQ(r.fields.selfCollision, w.fields.selfCollision);
  ASSERT_EQ(r.obstacles.size(), w.obstacles.size());
  for (std::size_t k = 0; k < w.obstacles.size(); ++k) {
    EXPECT_EQ(r.obstacles[k].name, w.obstacles[k].name);
    EXPECT_EQ(r.obstacles[k].kind, ObstacleKind::Primitive);
    EXPECT_EQ(r.obstacles[k].shape.type, w.obstacles[k].shape.type);
    EXPECT_EQ(r.obstacles[k].shape.size, w.obstacles[k].shape.size) << w.obstacles[k].name;
    expectSame(r.obstacles[k].pose, w.obstacles[k].pose, w.obstacles[k].name);
  }
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].joints, w.goals[0].joints);
  EXPECT_EQ(r.goals[0].jointTolerance, w.goals[0].jointTolerance);
  EXPECT_EQ(r.goals[0].dwell, w.goals[0].dwell);
  EXPECT_EQ(r.goals[0].position, w.goals[0].position);
  ASSERT_TRUE(r.goals[0].orientation.has_value());
  EXPECT_EQ(r.goals[0].orientation->coeffs(), w.goals[0].orientation->coeffs());
  EXPECT_EQ(r.planner.mode, w.planner.mode);
  const PlannerOptions &a = r.planner.options, &b = w.planner.options;
  EXPECT_EQ(a.algorithm, b.algorithm);
  EXPECT_EQ(a.timeLimit, b.timeLimit);
  EXPECT_EQ(a.clearance, b.clearance);
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.verifyResolution, b.verifyResolution);
  EXPECT_EQ(a.range, b.range);
  EXPECT_EQ(a.simplify, b.simplify);
  EXPECT_EQ(a.smooth, b.smooth);
  EXPECT_EQ(a.simplifyTimeLimit, b.simplifyTimeLimit);
  EXPECT_EQ(a.optimize, b.optimize);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(r.planner.maxReplans, w.planner.maxReplans);
  EXPECT_EQ(r.planner.waypointStep, w.planner.waypointStep);
  EXPECT_EQ(r.planner.waypointTolerance, w.planner.waypointTolerance);
  EXPECT_EQ(r.planner.waypointSpeed, w.planner.waypointSpeed);
  EXPECT_EQ(r.planner.stallProgress, w.planner.stallProgress);
  EXPECT_EQ(r.planner.goalRangeFraction, w.planner.goalRangeFraction);
  EXPECT_EQ(r.success.reachGoals, w.success.reachGoals);
  EXPECT_EQ(r.success.noCollision, w.success.noCollision);
  EXPECT_EQ(r.success.within, w.success.within);
  EXPECT_EQ(r.success.minClearance, w.success.minClearance);
  EXPECT_EQ(r.success.expectFailure, w.success.expectFailure);
}

TEST(WorldYaml, TaskSpaceGoalRoundTripAndRefusals) {
  test::TempDir tmp;
  WorldSpec w = mbmProblemWorld(problem(), kRobot, {}, MbmBenchmarkOptions{}, "mini.json");
  w.planner.mode = PlannerMode::Never;
  w.goals[0].joints.resize(0);
  w.goals[0].position = Vector3(0.4, 0.1, 0.45);
  w.goals[0].tolerance = 0.02;
  w.goals[0].orientationTolerance = 0.1;
  w.success.within = 3.0;
  w.success.minClearance = 0.004;
  const WorldSpec r = loadWorld(tmp.write("task.yaml", worldYaml(w)));
  EXPECT_EQ(r.planner.mode, PlannerMode::Never);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].joints.size(), 0);
  EXPECT_EQ(r.goals[0].position, w.goals[0].position);
  EXPECT_EQ(r.goals[0].tolerance, 0.02);
  EXPECT_EQ(r.goals[0].orientationTolerance, 0.1);
  EXPECT_LT(r.goals[0].orientation->angularDistance(*w.goals[0].orientation), 1e-15);
  EXPECT_EQ(r.success.within, 3.0);
  EXPECT_EQ(r.success.minClearance, 0.004);
  EXPECT_TRUE(r.fields.disabledPairs.empty());

  WorldSpec moving = w;
  moving.obstacles[1].motion.type = MotionType::ConstantVelocity;
  try {
    worldYaml(moving);
    FAIL() << "a moving obstacle was written";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "mini.json");
    EXPECT_EQ(e.element(), "obstacles.can.motion");
  }
  WorldSpec twice = w;
  twice.obstacles[1].name = "post";
  EXPECT_THROW(worldYaml(twice), LoadError);
}

}  // namespace
}  // namespace cosmos
