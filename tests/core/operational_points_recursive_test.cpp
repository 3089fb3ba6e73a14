// The recursive operational-space inverse inertia and bias (abiko (35-42)) against the direct
// formulas through M⁻¹ (abiko (9-11)), on the 24-DOF space robot and on generated chains and trees,
// fixed, free-flying and free-floating, with one to three operational points.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "allocation_counter.hpp"
#include "core/operational_points_recursive.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

struct Case {
  std::string name;
  std::function<Model()> make;
  BaseMode base;
  std::vector<std::pair<std::string, TaskType>> points;
};

Model generated(int arms, int bodiesPerArm, bool floating) {
  std::mt19937 rng(17);
  return test::randomArms(rng, arms, bodiesPerArm, floating);
}
Model tree(int bodies, bool floating) {
  std::mt19937 rng(23);
  return test::randomTree(rng, bodies, floating);
}
Model spaceRobotInZeroGravity() {
  Model model = test::loadRobot("space_robot.urdf");
  model.gravity.setZero();
  return model;
}

const std::vector<std::pair<std::string, TaskType>> kSpacePoints = {
    {"right_hand", TaskType::Pose},
    {"head", TaskType::Orientation},
    {"base", TaskType::Orientation}};

// A point at a body's origin moves only with the joints above that body (a revolute axis passes
// through its body's origin): the point sets below are chosen so that most states are regular.
const Case kCases[] = {
    {"space_free_flying", [] { return test::loadRobot("space_robot.urdf"); }, BaseMode::FreeFlying,
     kSpacePoints},
    {"space_free_floating", [] { return test::loadRobot("space_robot.urdf"); },
     BaseMode::FreeFloating, kSpacePoints},
    {"space_free_floating_zero_gravity",
     spaceRobotInZeroGravity,
     BaseMode::FreeFloating,
     {{"right_hand", TaskType::Pose}, {"left_hand", TaskType::Position}}},
    {"chain_fixed_1",
     [] { return generated(1, 12, false); },
     BaseMode::Fixed,
     {{"tool", TaskType::Pose}}},
    {"chain_fixed_3",
     [] { return generated(1, 12, false); },
     BaseMode::Fixed,
     {{"tool", TaskType::Pose}, {"link8", TaskType::Position}, {"link4", TaskType::Position}}},
    {"chain_floating_2",
     [] { return generated(1, 12, true); },
     BaseMode::FreeFloating,
     {{"tool", TaskType::Pose}, {"link7", TaskType::Position}}},
    {"two_arms_free_flying_3",
     [] { return generated(2, 8, true); },
     BaseMode::FreeFlying,
     {{"tool", TaskType::Pose}, {"link9", TaskType::Pose}, {"base", TaskType::Orientation}}},
    {"two_arms_free_floating_3",
     [] { return generated(2, 8, true); },
     BaseMode::FreeFloating,
     {{"tool", TaskType::Pose}, {"link9", TaskType::Position}, {"link5", TaskType::Orientation}}},
    {"tree_fixed_2",
     [] { return tree(20, false); },
     BaseMode::Fixed,
     {{"link19", TaskType::Position}, {"link4", TaskType::Position}}},
    {"tree_free_floating_3",
     [] { return tree(20, true); },
     BaseMode::FreeFloating,
     {{"tool", TaskType::Pose}, {"link16", TaskType::Position}, {"link9", TaskType::Position}}},
};

double relative(const MatrixX& a, const MatrixX& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

class RecursiveOperationalPoints : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    model = GetParam().make();
    for (const auto& [frame, type] : GetParam().points) {
      points.push_back({model.frameIndex(frame), type});
      ASSERT_GE(points.back().frame, 0) << frame;
    }
  }
  Model model;
  std::vector<OperationalPoint> points;
};

TEST_P(RecursiveOperationalPoints, EqualTheDirectFormulas) {
  Data direct(model), recursive(model);
  OperationalPoints opsDirect(model, points, GetParam().base);
  OperationalPoints opsRecursive(model, points, GetParam().base);
  OperationalPointsRecursion rec(model, opsRecursive);
  std::mt19937 rng(29);
  int regular = 0;
  for (int t = 0; t < 100; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    computeDynamicCoefficients(model, direct, q, v);
    const bool directRegular = computeOperationalPoints(model, direct, opsDirect);
    const bool recursiveRegular =
        computeOperationalPointsRecursive(model, recursive, q, v, opsRecursive, rec);
    // The recursions' own results: 1e-10 relative.
    EXPECT_LT(relative(opsRecursive.LambdaInv, opsDirect.LambdaInv), 1e-10) << "state " << t;
    EXPECT_LT(relative(opsRecursive.biasVelocity, opsDirect.biasVelocity), 1e-10) << "state " << t;
    if (!model.gravity.isZero(0.0)) {
      EXPECT_LT(relative(opsRecursive.biasGravity, opsDirect.biasGravity), 1e-10) << "state " << t;
    }
    if (!directRegular || !recursiveRegular) continue;
    ++regular;
    // After the inversion the error grows with Λ⁻¹'s condition number: 1e-8 relative.
    EXPECT_LT(relative(opsRecursive.Lambda, opsDirect.Lambda), 1e-8) << "state " << t;
    const double scale = opsDirect.Lambda.norm() * (opsDirect.biasVelocity.norm() + 1.0);
    EXPECT_LT((opsRecursive.mu - opsDirect.mu).norm(), 1e-8 * scale) << "state " << t;
    EXPECT_LT((opsRecursive.p - opsDirect.p).norm(),
              1e-8 * opsDirect.Lambda.norm() * (opsDirect.biasGravity.norm() + 1.0))
        << "state " << t;
  }
  EXPECT_GT(regular, 40) << "regular states";  // random trees: two points often nearly conflict
}

TEST_P(RecursiveOperationalPoints, AllocateNothing) {
  Data data(model);
  OperationalPoints ops(model, points, GetParam().base);
  OperationalPointsRecursion rec(model, ops);
  std::mt19937 rng(2);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  EXPECT_EQ(test::allocationsDuring(
                [&] { computeOperationalPointsRecursive(model, data, q, v, ops, rec); }),
            0);
}

INSTANTIATE_TEST_SUITE_P(Models, RecursiveOperationalPoints, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace cosmos
