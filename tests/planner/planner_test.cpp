// JointSpacePlanner: paths around a wall that blocks the straight motion, re-checked densely with
// the full proximity query (not the planner's own check); the clearance margin kept along the
// path; same seed → same plan; planners by name and the unknown-name error; invalid queries;
// IK goals.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "collision/collision_check.hpp"
#include "core/error.hpp"
#include "core/kinematics.hpp"
#include "core/urdf.hpp"
#include "planner/ik.hpp"
#include "planner/planner.hpp"
#include "test_world.hpp"

namespace cosmos {
namespace {

/// Smallest signed distance of any pair at q (computeProximity, ρ0 beyond the scene).
double minimumDistance(const CollisionModel& world, const VectorX& q) {
  const Model& model = test::panda().model;
  Data data(model);
  CollisionData cdata(world);
  forwardKinematics(model, data, q);
  computeProximity(world, cdata, data, 10.0);
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < cdata.count; ++k) d = std::min(d, cdata.proximities[k].distance);
  return d;
}

/// The smallest distance along a path, every segment sampled at `step` [rad] (‖Δq‖₂), and
/// whether every sample is within the joint limits.
struct DenseCheck {
  double minimumDistance = std::numeric_limits<double>::infinity();
  bool withinLimits = true;
  int samples = 0;
};

DenseCheck denseCheck(const CollisionModel& world, const std::vector<VectorX>& path, double step) {
  const Model& model = test::panda().model;
  DenseCheck check;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const VectorX delta = path[k] - path[k - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(delta.norm() / step)));
    for (int j = 0; j <= n; ++j) {
      const VectorX q = path[k - 1] + delta * (static_cast<double>(j) / n);
      check.withinLimits = check.withinLimits &&
                           (q.array() >= model.lowerPosition.array() - 1e-9).all() &&
                           (q.array() <= model.upperPosition.array() + 1e-9).all();
      check.minimumDistance = std::min(check.minimumDistance, minimumDistance(world, q));
      ++check.samples;
    }
  }
  return check;
}

const VectorX kStart = test::ready(-1.2);
const VectorX kGoal = test::ready(1.2);

TEST(Planner, TheStraightMotionIsBlocked) {
  const CollisionModel world = test::wallWorld();
  JointSpacePlanner planner(test::panda().model, world, {});
  EXPECT_TRUE(planner.checkState(kStart).valid) << planner.checkState(kStart).reason;
  EXPECT_TRUE(planner.checkState(kGoal).valid) << planner.checkState(kGoal).reason;
  EXPECT_FALSE(planner.checkMotion(kStart, kGoal));
  EXPECT_LT(denseCheck(world, {kStart, kGoal}, 0.01).minimumDistance, 0.0);
}

// The planner checks motions at 1/32 rad; the re-check samples ten times denser (1/320 rad ≈
// 3 mrad, under 1 mm of hand motion at the Panda's ≈ 1 m reach) with an independent query. With
// clearance 0 a sampled path may graze an obstacle between two checked states by up to the hand
// motion of half a step (≈ 1.6 cm at 1/32 rad); a 2 cm clearance covers it, so the dense
// re-check must find no contact at all.
TEST(Planner, PathIsCollisionFreeWhenRecheckedDensely) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.clearance = 0.02;
  const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(plan.success) << plan.status;
  EXPECT_EQ(plan.status, "Exact solution");
  EXPECT_EQ(plan.path.front(), kStart);
  EXPECT_EQ(plan.path.back(), kGoal);
  EXPECT_GE(plan.path.size(), 3u);  // the straight motion is blocked: some waypoint
  EXPECT_GT(plan.statesChecked, 0);
  EXPECT_GT(plan.planningTime, 0.0);
  EXPECT_GE(plan.totalTime, plan.planningTime + plan.simplifyTime);
  const DenseCheck dense = denseCheck(world, plan.path, 1.0 / 320.0);
  EXPECT_TRUE(dense.withinLimits);
  EXPECT_GT(dense.minimumDistance, 0.0);
  // The planner's own states keep the clearance (the independent query agrees to 1e-5 m).
  for (const VectorX& q : plan.path) EXPECT_GT(minimumDistance(world, q), 0.02 - 1e-5);
}

// At clearance 0 the path is verified at 1/320 rad near obstacles: a re-check at 1/640 rad may
// find at most a graze of the motion of half a verification step (‖ρ‖₂·(1/320)/2 ≤ 3.3 mm for the
// Panda, see mbm_test.cpp), and without the verification (1/32 rad only) the same bound would be
// ten times larger.
TEST(Planner, VerifiedPathAtZeroClearanceGrazesAtMostHalfAVerificationStep) {
  const CollisionModel world = test::wallWorld();
  const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, {});
  ASSERT_TRUE(plan.success) << plan.status;
  EXPECT_GE(plan.attempts, 1);
  EXPECT_GT(denseCheck(world, plan.path, 1.0 / 640.0).minimumDistance, -0.0033);
}

TEST(Planner, ClearanceIsKeptAlongThePath) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.clearance = 0.05;
  const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(plan.success) << plan.status;
  // Verified: below the clearance only between two states 1/320 rad apart, by ≤ 3.3 mm.
  EXPECT_GT(denseCheck(world, plan.path, 1.0 / 640.0).minimumDistance, 0.05 - 0.0033);
}

TEST(Planner, SameSeedSamePlan) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.seed = 7;
  const PlanResult a = planPath(test::panda().model, world, kStart, kGoal, options);
  const PlanResult b = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(a.success && b.success);
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t k = 0; k < a.path.size(); ++k) EXPECT_EQ(a.path[k], b.path[k]) << "vertex " << k;
  EXPECT_EQ(a.statesChecked, b.statesChecked);
  // One planner object planning twice gives the same plan too.
  JointSpacePlanner planner(test::panda().model, world, options);
  const PlanResult c = planner.plan(kStart, kGoal);
  const PlanResult d = planner.plan(kStart, kGoal);
  ASSERT_EQ(c.path.size(), a.path.size());
  ASSERT_EQ(d.path.size(), a.path.size());
  for (std::size_t k = 0; k < a.path.size(); ++k) {
    EXPECT_EQ(c.path[k], a.path[k]);
    EXPECT_EQ(d.path[k], a.path[k]);
  }
  // Another seed explores differently (the comparison above is not vacuous).
  options.seed = 8;
  const PlanResult e = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(e.success);
  EXPECT_NE(e.statesChecked, a.statesChecked);
}

TEST(Planner, UnknownPlannerNameListsTheKnownOnes) {
  PlannerOptions options;
  options.algorithm = "RRTFast";
  try {
    JointSpacePlanner planner(test::panda().model, test::panda().robot, options);
    FAIL() << "no error for an unknown planner";
  } catch (const LoadError& e) {
    const std::string message = e.what();
    EXPECT_EQ(e.element(), "planner algorithm 'RRTFast'");
    EXPECT_EQ(e.reason(), "unknown OMPL geometric planner");
    for (const char* name : {"RRTConnect", "PRM", "RRTstar", "BITstar", "KPIECE1"})
      EXPECT_NE(message.find(name), std::string::npos) << name << " not in: " << message;
  }
}

TEST(Planner, BadNumbersAreLoadErrors) {
  PlannerOptions options;
  options.timeLimit = 0.0;
  EXPECT_THROW(checkPlannerOptions(options), LoadError);
  options = {};
  options.resolution = std::nan("");
  EXPECT_THROW(checkPlannerOptions(options), LoadError);
  options = {};
  options.range = -1.0;
  EXPECT_THROW(checkPlannerOptions(options), LoadError);
  EXPECT_NO_THROW(checkPlannerOptions(PlannerOptions{}));
}

// A few planners of different families by name, on the wall problem: each finds a path that the
// dense re-check accepts (asymptotically optimal ones stop at their first solution).
class NamedPlanner : public ::testing::TestWithParam<const char*> {};

TEST_P(NamedPlanner, SolvesTheWallProblem) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.algorithm = GetParam();
  options.clearance = 0.02;
  options.timeLimit = 5.0;
  const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(plan.success) << plan.status;
  EXPECT_GT(denseCheck(world, plan.path, 1.0 / 160.0).minimumDistance, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Planners, NamedPlanner,
                         ::testing::Values("RRTConnect", "RRTstar", "PRM", "BITstar", "KPIECE1",
                                           "LBKPIECE1"));

TEST(Planner, InvalidStartOrGoalIsReportedWithoutSearching) {
  const CollisionModel world = test::wallWorld();
  JointSpacePlanner planner(test::panda().model, world, {});
  VectorX outside = kStart;
  outside[3] = 0.1;  // panda_joint4 upper limit −0.0698
  PlanResult plan = planner.plan(outside, kGoal);
  EXPECT_FALSE(plan.success);
  EXPECT_EQ(plan.status.rfind("invalid start: panda_joint4 = 0.1 above its upper limit", 0), 0u)
      << plan.status;
  EXPECT_EQ(plan.planningTime, 0.0);

  const VectorX inWall = test::ready(0.0);  // the hand in the wall
  plan = planner.plan(kStart, inWall);
  EXPECT_FALSE(plan.success);
  EXPECT_NE(plan.status.find("invalid goal: "), std::string::npos);
  EXPECT_NE(plan.status.find("obstacle 'wall'"), std::string::npos) << plan.status;
  EXPECT_EQ(plan.statesChecked, 2);
}

TEST(Planner, StateCheckNamesTheSelfCollidingLinks) {
  const Model& model = test::panda().model;
  JointSpacePlanner planner(model, test::panda().robot, {});
  // The first self-colliding state of a fixed random sequence (there is no obstacle).
  std::mt19937 rng(17);
  StateCheck check;
  for (int k = 0; k < 1000 && check.valid; ++k) {
    VectorX q(7);
    for (int i = 0; i < 7; ++i)
      q[i] = std::uniform_real_distribution<double>(model.lowerPosition[i],
                                                    model.upperPosition[i])(rng);
    check = planner.checkState(q);
  }
  ASSERT_FALSE(check.valid);
  EXPECT_TRUE(check.collision);
  EXPECT_TRUE(check.pair.self);
  EXPECT_EQ(check.joint, -1);
  const std::string& a = test::panda().robot.geometries[check.pair.geometry].link;
  const std::string& b = test::panda().robot.geometries[check.pair.other].link;
  EXPECT_NE(check.reason.find("(" + a + ") within 0 m of "), std::string::npos) << check.reason;
  EXPECT_NE(check.reason.find("(" + b + ")"), std::string::npos) << check.reason;
}

TEST(Planner, FloatingBaseIsRejected) {
  UrdfOptions floating;
  floating.floatingBase = true;
  const Model model = loadUrdf(test::kPandaHand, floating);
  const CollisionModel robot = loadCollisionModel(model, test::kPandaHand);
  EXPECT_THROW(JointSpacePlanner(model, robot, {}), LoadError);
}

TEST(Ik, ReachesThePoseOfAKnownConfiguration) {
  const Model& model = test::panda().model;
  const int frame = model.frameIndex("panda_grasptarget");
  Data data(model);
  VectorX target(7);
  target << 0.4, -0.2, 0.3, -2.0, 0.2, 1.9, 0.5;
  forwardKinematics(model, data, target);
  const SE3 X = framePlacement(model, data, frame);
  const std::vector<VectorX> solutions = ikSolutions(model, frame, X, test::ready());
  ASSERT_FALSE(solutions.empty());
  for (const VectorX& q : solutions) {
    forwardKinematics(model, data, q);
    const SE3 Y = framePlacement(model, data, frame);
    EXPECT_LT((Y.p - X.p).norm(), 1e-5);
    EXPECT_LT(Eigen::AngleAxisd(Y.R * X.R.transpose()).angle(), 1e-4);
    EXPECT_TRUE((q.array() >= model.lowerPosition.array()).all());
    EXPECT_TRUE((q.array() <= model.upperPosition.array()).all());
  }
  // Sorted by distance from the initial configuration.
  for (std::size_t k = 1; k < solutions.size(); ++k)
    EXPECT_LE((solutions[k - 1] - test::ready()).norm(), (solutions[k] - test::ready()).norm());
}

TEST(Ik, PlanToPoseEndsAtThePose) {
  const Model& model = test::panda().model;
  const CollisionModel world = test::wallWorld();
  const int frame = model.frameIndex("panda_grasptarget");
  Data data(model);
  forwardKinematics(model, data, kGoal);
  const SE3 X = framePlacement(model, data, frame);
  PlannerOptions options;
  options.clearance = 0.02;  // as in PathIsCollisionFreeWhenRecheckedDensely
  JointSpacePlanner planner(model, world, options);
  const PlanResult plan = planToPose(planner, model, kStart, frame, X);
  ASSERT_TRUE(plan.success) << plan.status;
  forwardKinematics(model, data, plan.path.back());
  EXPECT_LT((framePlacement(model, data, frame).p - X.p).norm(), 1e-5);
  EXPECT_GT(denseCheck(world, plan.path, 1.0 / 160.0).minimumDistance, 0.0);

  // A pose out of reach has no IK solution.
  SE3 far = X;
  far.p = Vector3(2.0, 0.0, 0.5);
  EXPECT_EQ(planToPose(planner, model, kStart, frame, far).status, "no IK solution");
}

}  // namespace
}  // namespace cosmos
