// JointSpacePlanner: paths around a wall that blocks the straight motion, re-checked densely with
// the full proximity query (not the planner's own check); the clearance margin kept along the
// path; same seed → same plan; planners by name and the unknown-name error; invalid queries;
// IK goals.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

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

/// Whether two plans are the same to the bit: every vertex and the number of states checked.
bool samePlan(const PlanResult& a, const PlanResult& b) {
  return a.success && b.success && a.path == b.path && a.statesChecked == b.statesChecked;
}

PlanResult planWall(const CollisionModel& world, std::uint32_t seed,
                    const std::string& algorithm = "RRTConnect", bool reverse = false) {
  PlannerOptions options;
  options.seed = seed;
  options.algorithm = algorithm;
  options.timeLimit = 5.0;
  return planPath(test::panda().model, world, reverse ? kGoal : kStart, reverse ? kStart : kGoal,
                  options);
}

TEST(Planner, SameSeedSamePlan) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.seed = 7;
  const PlanResult a = planPath(test::panda().model, world, kStart, kGoal, options);
  const PlanResult b = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(a.success && b.success);
  EXPECT_TRUE(samePlan(a, b));
  // One planner object planning twice gives the same plan too.
  JointSpacePlanner planner(test::panda().model, world, options);
  EXPECT_TRUE(samePlan(planner.plan(kStart, kGoal), a));
  EXPECT_TRUE(samePlan(planner.plan(kStart, kGoal), a));
  // Another seed explores differently (the comparison above is not vacuous).
  options.seed = 8;
  const PlanResult e = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(e.success);
  EXPECT_NE(e.statesChecked, a.statesChecked);
  EXPECT_NE(e.path, a.path);
}

// A plan depends on its seed, not on what the process planned before: unrelated plans with other
// seeds, the other way and with a planner that is run one at a time (KPIECE1) change nothing.
TEST(Planner, EarlierPlansDoNotChangeAPlan) {
  const CollisionModel world = test::wallWorld();
  for (const char* algorithm : {"RRTConnect", "KPIECE1"}) {
    const PlanResult reference = planWall(world, 7, algorithm);
    ASSERT_TRUE(reference.success) << algorithm << ": " << reference.status;
    planWall(world, 8, "RRTConnect", true);
    planWall(world, 9, "KPIECE1");
    planWall(world, 10, "RRT");
    EXPECT_TRUE(samePlan(planWall(world, 7, algorithm), reference)) << algorithm;
    EXPECT_FALSE(samePlan(planWall(world, 8, algorithm), reference)) << algorithm;
  }
}

// Plans of one seed made concurrently on four threads, each interleaved with plans of other seeds
// and planners, equal the plan made alone: RRTConnect seeds every RNG of its own from the plan's
// seed, KPIECE1 (a random projection it makes itself) is planned one at a time.
TEST(Planner, ConcurrentPlansDependOnTheirSeedOnly) {
  const CollisionModel world = test::wallWorld();
  const std::vector<std::string> algorithms = {"RRTConnect", "KPIECE1"};
  std::vector<PlanResult> reference;
  for (const std::string& algorithm : algorithms)
    reference.push_back(planWall(world, 7, algorithm));
  constexpr int kThreads = 4;
  constexpr int kRounds = 3;
  std::vector<std::vector<PlanResult>> plans(kThreads);
  std::vector<std::thread> threads;
  for (int i = 0; i < kThreads; ++i)
    threads.emplace_back([&, i] {
      for (int k = 0; k < kRounds; ++k) {
        planWall(world, 100 + 10 * i + k, algorithms[(i + k + 1) % 2], k % 2 == 1);
        plans[i].push_back(planWall(world, 7, algorithms[(i + k) % 2]));
      }
    });
  for (std::thread& t : threads) t.join();
  for (int i = 0; i < kThreads; ++i)
    for (int k = 0; k < kRounds; ++k)
      EXPECT_TRUE(samePlan(plans[i][k], reference[(i + k) % 2]))
          << "thread " << i << ", round " << k << ", " << algorithms[(i + k) % 2];
}

// Every planner by name, planned on two threads at once (one going through the list forwards, the
// other backwards, so that each plan runs beside another planner's): a result that says it is
// reproducible is the same on both; the planners whose threads race say they are not.
TEST(Planner, EveryReproduciblePlanIsTheSameOnAnyThread) {
  const CollisionModel world = test::wallWorld();
  const std::vector<std::string>& names = plannerNames();
  const auto planAll = [&](bool backwards, std::vector<PlanResult>& plans) {
    plans.resize(names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      const std::size_t i = backwards ? names.size() - 1 - k : k;
      PlannerOptions options;
      options.algorithm = names[i];
      options.seed = 7;
      options.timeLimit = 0.1;  // the slow ones time out and are not compared
      plans[i] = planPath(test::panda().model, world, kStart, kGoal, options);
    }
  };
  std::vector<PlanResult> forwards, backwards;
  std::thread other([&] { planAll(true, backwards); });
  planAll(false, forwards);
  other.join();
  int compared = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "PRM" || names[i] == "PRMstar" || names[i] == "SPARS" ||
        names[i] == "SPARStwo") {
      EXPECT_FALSE(forwards[i].reproducible) << names[i];
    } else if (forwards[i].reproducible && backwards[i].reproducible) {
      EXPECT_TRUE(samePlan(forwards[i], backwards[i])) << names[i];
      ++compared;
    }
  }
  // 16 of the 31 others solve the wall within 0.1 s on the 2-core development machine.
  EXPECT_GE(compared, 12);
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

// Each option outside its range is a LoadError naming it, with the value and the range.
TEST(Planner, OutOfRangeOptionsAreLoadErrors) {
  struct Case {
    const char* name;
    void (*set)(PlannerOptions&);
    const char* element;
    const char* reason;
  };
  const Case cases[] = {
      {"zero time limit", [](PlannerOptions& o) { o.timeLimit = 0.0; }, "planner time limit",
       "is 0 s (must be in (0, 86400] s)"},
      {"infinite time limit",
       [](PlannerOptions& o) { o.timeLimit = std::numeric_limits<double>::infinity(); },
       "planner time limit", "is inf s (must be in (0, 86400] s)"},
      {"negative clearance", [](PlannerOptions& o) { o.clearance = -0.01; }, "planner clearance",
       "is -0.01 m (must be finite and ≥ 0 m)"},
      {"NaN clearance", [](PlannerOptions& o) { o.clearance = std::nan(""); }, "planner clearance",
       "is nan m (must be finite and ≥ 0 m)"},
      {"zero resolution", [](PlannerOptions& o) { o.resolution = 0.0; }, "planner resolution",
       "is 0 rad (must be finite and ≥ 1e-06 rad)"},
      {"nanoradian resolution", [](PlannerOptions& o) { o.resolution = 1e-9; },
       "planner resolution", "is 1e-09 rad (must be finite and ≥ 1e-06 rad)"},
      {"NaN resolution", [](PlannerOptions& o) { o.resolution = std::nan(""); },
       "planner resolution", "is nan rad (must be finite and ≥ 1e-06 rad)"},
      {"negative verification", [](PlannerOptions& o) { o.verifyResolution = -1.0; },
       "planner verification resolution", "is -1 rad (must be 0 (none) or finite and ≥ 1e-06 rad)"},
      {"negative range", [](PlannerOptions& o) { o.range = -1.0; }, "planner range",
       "is -1 rad (must be 0 (OMPL's default) or positive and finite)"},
      {"zero simplification time", [](PlannerOptions& o) { o.simplifyTimeLimit = 0.0; },
       "planner simplification time limit", "is 0 s (must be in (0, 86400] s)"},
      {"negative sphere overshoot", [](PlannerOptions& o) { o.sphereOvershoot = -0.01; },
       "planner sphere overshoot",
       "is -0.01 m (must be 0 (exact check only) or positive and finite)"},
  };
  for (const Case& c : cases) {
    PlannerOptions options;
    c.set(options);
    try {
      checkPlannerOptions(options);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const LoadError& e) {
      EXPECT_EQ(e.element(), c.element) << c.name;
      EXPECT_EQ(e.reason(), c.reason) << c.name;
    }
    EXPECT_THROW(JointSpacePlanner(test::panda().model, test::panda().robot, options), LoadError)
        << c.name;
  }
  EXPECT_NO_THROW(checkPlannerOptions(PlannerOptions{}));
  PlannerOptions edges;
  edges.resolution = kMinPlannerResolution;
  edges.verifyResolution = 0.0;
  edges.range = 0.0;
  edges.timeLimit = kMaxPlannerTimeLimit;
  EXPECT_NO_THROW(checkPlannerOptions(edges));
}

// At the finest resolution a motion check takes seconds (2.6 rad, OMPL's default range, at 1e-6
// rad: 2.6e6 states of ≈ 1.5 µs), yet the plan ends at its time limit. The bound below is 20× the
// limit: the time a plan overruns its deadline by is one state check plus the setup.
TEST(Planner, TimeLimitHoldsAtTheFinestResolution) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.resolution = kMinPlannerResolution;
  options.range = 0.0;
  options.timeLimit = 0.05;
  const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, options);
  EXPECT_FALSE(plan.success);
  EXPECT_FALSE(plan.reproducible);
  EXPECT_LT(plan.totalTime, 1.0) << plan.status;

  // The straight motion without obstacles is valid, but not known to be within the time limit.
  JointSpacePlanner planner(test::panda().model, test::panda().robot, options);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(planner.checkMotion(kStart, kGoal));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  EXPECT_TRUE(planner.checkMotion(kStart, kGoal, 0.0, 1.0 / 32.0));
}

// SPARS and SPARStwo assert that a state they found valid still is (si_->isValid(state)): a time
// limit may fail motion checks, never a state asked about on its own. Time limits of a few
// milliseconds end searches at every point of their construction; the process must not abort.
TEST(Planner, TimeLimitsNeverMakeAValidStateInvalid) {
  const CollisionModel world = test::wallWorld();
  for (const char* name : {"SPARS", "SPARStwo"}) {
    for (const double limit : {0.001, 0.003, 0.01, 0.03}) {
      PlannerOptions options;
      options.algorithm = name;
      options.seed = 7;
      options.timeLimit = limit;
      const PlanResult plan = planPath(test::panda().model, world, kStart, kGoal, options);
      EXPECT_FALSE(plan.status.empty()) << name << " " << limit;
    }
  }
}

// A simplification cut short by its time limit leaves a valid path that says it is not
// reproducible; a verification cut short fails the plan.
TEST(Planner, SimplificationTimeLimitIsReported) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.clearance = 0.02;
  options.verifyResolution = 0.0;
  const PlanResult full = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(full.success) << full.status;
  EXPECT_TRUE(full.reproducible);
  options.simplifyTimeLimit = 1e-9;
  const PlanResult cut = planPath(test::panda().model, world, kStart, kGoal, options);
  ASSERT_TRUE(cut.success) << cut.status;
  EXPECT_FALSE(cut.reproducible);
  EXPECT_GT(cut.path.size(), full.path.size());  // not shortcut
  EXPECT_GT(denseCheck(world, cut.path, 1.0 / 320.0).minimumDistance, 0.0);

  options.verifyResolution = 1.0 / 320.0;
  const PlanResult unverified = planPath(test::panda().model, world, kStart, kGoal, options);
  EXPECT_FALSE(unverified.success);
  EXPECT_EQ(unverified.status, "Timeout (verification)");
  EXPECT_FALSE(unverified.reproducible);
}

// A resolution beyond the space's diameter checks each motion at its ends and middle (OMPL takes
// no fraction of the extent ≥ 1); the verification then halves it until the path passes.
TEST(Planner, CoarseResolutionPlans) {
  const CollisionModel world = test::wallWorld();
  PlannerOptions options;
  options.resolution = 100.0;
  PlanResult plan;
  EXPECT_NO_THROW(plan = planPath(test::panda().model, world, kStart, kGoal, options));
  ASSERT_TRUE(plan.success) << plan.status;
  EXPECT_GT(plan.attempts, 1);
  EXPECT_GT(denseCheck(world, plan.path, 1.0 / 640.0).minimumDistance, -0.0033);
}

// A few planners of different families by name, on the wall problem: each finds a path that the
// dense re-check accepts (asymptotically optimal ones stop at their first solution). Not
// LBKPIECE1: with some draws of the space's random projection (made from OMPL's process-wide
// seed generator when the space is built) it does not solve this problem in 5 s, and OMPL 1.5's
// recursive removal of its lazy tree then overflows the stack (SIGSEGV in
// LBKPIECE1::removeMotion); BKPIECE1 is the same family without the lazy tree.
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
                                           "BKPIECE1"));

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

TEST(Ik, ValidSolutionsSkipThoseThroughAnObstacle) {
  // A position goal whose nearest solution puts the elbow where a ball is: the valid solutions
  // keep the ball clear.
  const Model& model = test::panda().model;
  const int frame = model.frameIndex("panda_grasptarget");
  Data data(model);
  VectorX target(7);
  target << 0.4, -0.2, 0.3, -2.0, 0.2, 1.9, 0.5;
  forwardKinematics(model, data, target);
  const SE3 X = framePlacement(model, data, frame);
  IkOptions ik;
  ik.orientation = false;
  const std::vector<VectorX> all = ikSolutions(model, frame, X, test::ready(), ik);
  ASSERT_GE(all.size(), 2u);
  forwardKinematics(model, data, all.front());
  CollisionModel world = test::panda().robot;
  const int elbow = model.frameIndex("panda_link4");
  world.addObstacle("ball", Shape::sphere(0.06),
                    SE3{Matrix3::Identity(), framePlacement(model, data, elbow).p});
  PlannerOptions options;
  options.clearance = 0.0;
  JointSpacePlanner planner(model, world, options);
  ASSERT_FALSE(planner.checkState(all.front()).valid);
  const std::vector<VectorX> valid =
      validIkSolutions(planner, model, frame, X, test::ready(), ik, 0.0);
  ASSERT_FALSE(valid.empty());
  for (const VectorX& q : valid) EXPECT_TRUE(planner.checkState(q).valid);
  // A ball on the hand's goal itself: no solution is valid, and the first round's are returned
  // for the planner to say why.
  world.addObstacle("on the goal", Shape::sphere(0.05), SE3{Matrix3::Identity(), X.p});
  JointSpacePlanner blocked(model, world, options);
  const std::vector<VectorX> none =
      validIkSolutions(blocked, model, frame, X, test::ready(), ik, 0.0);
  ASSERT_EQ(none.size(), all.size());
  for (const VectorX& q : none) EXPECT_FALSE(blocked.checkState(q).valid);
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
