// Several operational points at once (abiko (8-11)) on fixed, free-flying and free-floating bases:
// the decoupling identity under the plant's own dynamics, the single-point quantities for one
// point, singular stacks, bad input.
#include <gtest/gtest.h>

#include <random>

#include "allocation_counter.hpp"
#include "core/aba.hpp"
#include "core/operational_points.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

struct PointSpec {
  const char* frame;
  TaskType type;
};

struct Case {
  std::string name;
  std::string robot;
  BaseMode base;
  std::vector<PointSpec> points;
};

// The §VII setup: right hand pose, head and base orientations; and a fixed-base arm.
const Case kCases[] = {
    {"panda_fixed",
     "panda.urdf",
     BaseMode::Fixed,
     {{"panda_link8", TaskType::Orientation}, {"panda_link5", TaskType::Position}}},
    {"space_free_flying",
     "space_robot.urdf",
     BaseMode::FreeFlying,
     {{"right_hand", TaskType::Pose},
      {"head", TaskType::Orientation},
      {"base", TaskType::Orientation}}},
    {"space_free_floating",
     "space_robot.urdf",
     BaseMode::FreeFloating,
     {{"right_hand", TaskType::Pose},
      {"head", TaskType::Orientation},
      {"base", TaskType::Orientation}}},
};

std::vector<OperationalPoint> pointsOf(const Model& model, const std::vector<PointSpec>& specs) {
  std::vector<OperationalPoint> points;
  for (const PointSpec& s : specs) points.push_back({model.frameIndex(s.frame), s.type});
  return points;
}

class OperationalPointsCase : public ::testing::TestWithParam<Case> {};

TEST_P(OperationalPointsCase, CommandYieldsTheCommandedAccelerationOfEveryPoint) {
  // Γ = J_τᵀ (Λ ẍ* + μ + p) + Nᵀ Γ₀ on the full dynamics (a free-floating base gets no wrench):
  // J q̈ + J̇ q̇ = ẍ* for every point at once, whatever Γ₀ (abiko (8, 11)).
  const Model model = test::loadRobot(GetParam().robot);
  Data data(model), plant(model);
  OperationalPoints ops(model, pointsOf(model, GetParam().points), GetParam().base);
  std::mt19937 rng(8);
  int checked = 0;
  for (int t = 0; t < 40; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    computeDynamicCoefficients(model, data, q, v);
    if (!computeOperationalPoints(model, data, ops)) continue;
    ++checked;
    const VectorX xddStar = test::randomVector(ops.m, rng, 2.0);
    const VectorX gamma0 = test::randomVector(ops.nActuated, rng, 5.0);
    VectorX tau = VectorX::Zero(model.nv);
    tau.tail(ops.nActuated) = ops.Jtorque.transpose() * (ops.Lambda * xddStar + ops.mu + ops.p) +
                              ops.N.transpose() * gamma0;
    const VectorX qdd = aba(model, plant, q, v, tau);
    const VectorX xdd = ops.J * qdd + ops.h;
    // Λ reaches 1e4 (the light wrist about its axis): 1e-7 relative to the command and torques.
    EXPECT_LT((xdd - xddStar).norm(), 1e-7 * (1.0 + tau.norm())) << "state " << t;
  }
  EXPECT_GT(checked, 20);
}

TEST_P(OperationalPointsCase, ServoRateEvaluationAllocatesNothing) {
  const Model model = test::loadRobot(GetParam().robot);
  Data data(model);
  OperationalPoints ops(model, pointsOf(model, GetParam().points), GetParam().base);
  std::mt19937 rng(1);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  computeDynamicCoefficients(model, data, q, v);
  EXPECT_EQ(test::allocationsDuring([&] { computeOperationalPoints(model, data, ops); }), 0);
}

INSTANTIATE_TEST_SUITE_P(Bases, OperationalPointsCase, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

TEST(OperationalPoints, OnePointEqualsTheSinglePointQuantities) {
  // p = 1 on a fixed base is core/operational_space: the same Λ, μ, p, N to round-off.
  const Model model = test::loadRobot("panda.urdf");
  const int frame = model.frameIndex("panda_link8");
  Data data(model);
  OperationalSpace os(model, frame, TaskType::Pose);
  OperationalPoints ops(model, {{frame, TaskType::Pose}}, BaseMode::Fixed);
  std::mt19937 rng(3);
  for (int t = 0; t < 20; ++t) {
    computeDynamicCoefficients(model, data, test::randomConfiguration(model, rng),
                               test::randomVector(model.nv, rng));
    EXPECT_EQ(computeOperationalSpace(model, data, os), computeOperationalPoints(model, data, ops));
    const double scale = MatrixX(os.Lambda).norm();
    EXPECT_LT((MatrixX(os.Lambda) - ops.Lambda).norm(), 1e-10 * scale);
    EXPECT_LT((VectorX(os.mu) - ops.mu).norm(), 1e-10 * (1.0 + VectorX(os.mu).norm()));
    EXPECT_LT((VectorX(os.p) - ops.p).norm(), 1e-10 * (1.0 + VectorX(os.p).norm()));
    EXPECT_LT((os.N - ops.N).norm(), 1e-10 * (1.0 + os.N.norm()));
  }
}

TEST(OperationalPoints, ConflictingPointsAreFadedOutNotInverted) {
  // The same frame's position twice: Λ⁻¹ has rank 3 of 6, so three directions are singular (khatib
  // §5) and Λ stays finite and bounded.
  const Model model = test::loadRobot("panda.urdf");
  const int frame = model.frameIndex("panda_link8");
  Data data(model);
  OperationalPoints ops(model, {{frame, TaskType::Position}, {frame, TaskType::Position}},
                        BaseMode::Fixed);
  std::mt19937 rng(5);
  computeDynamicCoefficients(model, data, test::randomConfiguration(model, rng),
                             test::randomVector(model.nv, rng));
  bool regular = true;
  EXPECT_EQ(test::allocationsDuring([&] { regular = computeOperationalPoints(model, data, ops); }),
            0);
  EXPECT_FALSE(regular);
  EXPECT_EQ(ops.singularDirections, 3);
  EXPECT_TRUE(ops.Lambda.allFinite() && ops.mu.allFinite() && ops.N.allFinite());
  // The faded inverse is Λ⁻¹'s pseudo-inverse on its range: Λ Λ⁻¹ Λ = Λ.
  EXPECT_LT((ops.Lambda * ops.LambdaInv * ops.Lambda - ops.Lambda).norm(),
            1e-8 * ops.Lambda.norm());
}

TEST(OperationalPoints, BadInputIsNamed) {
  const Model panda = test::loadRobot("panda.urdf");
  const Model space = test::loadRobot("space_robot.urdf");
  const auto message = [](auto make) {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message([&] { OperationalPoints(panda, {}, BaseMode::Fixed); }),
            "OperationalPoints: no operational point");
  const std::vector<OperationalPoint> sevenPoses(7, {1, TaskType::Pose});
  EXPECT_EQ(message([&] { OperationalPoints(panda, sevenPoses, BaseMode::Fixed); }),
            "OperationalPoints: 42 task rows, more than 36");
  EXPECT_EQ(message([&] {
              OperationalPoints(panda, {{999, TaskType::Pose}}, BaseMode::Fixed);
            }),
            "OperationalPoints: frame 999 does not exist in model '" + panda.name + "'");
  EXPECT_EQ(message([&] {
              OperationalPoints(panda, {{1, TaskType::Pose}}, BaseMode::FreeFloating);
            }),
            "OperationalPoints: model '" + panda.name + "' has no floating joint to fly or float");
  EXPECT_EQ(message([&] {
              OperationalPoints(space, {{1, TaskType::Pose}}, BaseMode::Fixed);
            }),
            "OperationalPoints: model '" + space.name + "' has a floating joint: not a fixed base");
}

}  // namespace
}  // namespace cosmos
