// Operational-space quantities (khatib (13, 27-28)) against their naive definitions and the
// closed-loop identities they promise; singular configurations (khatib §5).
#include <gtest/gtest.h>

#include <random>

#include <Eigen/SVD>

#include "core/aba.hpp"
#include "core/jacobian.hpp"
#include "core/operational_space.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

struct Case {
  std::string robot;
  std::string frame;
  TaskType type;
  std::string name;
};

class OperationalSpaceProperties : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    model = test::loadRobot(GetParam().robot);
    frame = model.frameIndex(GetParam().frame);
    ASSERT_GE(frame, 0);
  }
  Model model;
  int frame = -1;
  std::mt19937 rng{7};
};

TEST_P(OperationalSpaceProperties, MatchesNaiveFormulasAwayFromSingularities) {
  Data data(model);
  OperationalSpace os(model, frame, GetParam().type);
  int checked = 0;
  for (int t = 0; t < 40; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    computeDynamicCoefficients(model, data, q, v);
    if (!computeOperationalSpace(model, data, os)) continue;  // near a singularity: other test
    ++checked;
    const MatrixX Minv = data.Minv;
    const MatrixX LambdaNaive = (os.J * Minv * os.J.transpose()).inverse();
    const double scale = LambdaNaive.norm();
    // Λ may be large near (but outside) the singular band; compare relative to its size.
    EXPECT_LT((MatrixX(os.Lambda) - LambdaNaive).norm(), 1e-9 * scale);
    const MatrixX Jbar = Minv * os.J.transpose() * LambdaNaive;
    // J̄ is a generalized inverse of J: J J̄ = I.
    EXPECT_LT((os.J * os.Jbar - MatrixX::Identity(os.m, os.m)).norm(), 1e-8);
    EXPECT_LT((os.Jbar - Jbar).norm(), 1e-8 * std::max(1.0, Jbar.norm()));
    // Null-space torques Nᵀ Γ₀ produce no task acceleration: J M⁻¹ Nᵀ = 0.
    EXPECT_LT((os.J * Minv * os.N.transpose()).norm(), 1e-8 * std::max(1.0, Minv.norm()));
    // p = J̄ᵀ g, μ = J̄ᵀ (nle − g) − Λ J̇ q̇.
    const VectorX p = Jbar.transpose() * data.g;
    const VectorX mu = Jbar.transpose() * (data.nle - data.g) - LambdaNaive * os.h;
    EXPECT_LT((VectorX(os.p) - p).norm(), 1e-8 * std::max(1.0, p.norm()));
    EXPECT_LT((VectorX(os.mu) - mu).norm(), 1e-8 * std::max(1.0, mu.norm()));
  }
  EXPECT_GT(checked, 10);
}

TEST_P(OperationalSpaceProperties, DecouplingCommandYieldsTheCommandedTaskAcceleration) {
  // Γ = Jᵀ (Λ ẍ* + μ + p) makes the plant's task acceleration J q̈ + J̇ q̇ equal ẍ* (khatib (9)
  // with F = Λ ẍ* + μ + p), whatever null-space torque Nᵀ Γ₀ is added.
  Data data(model), plant(model);
  OperationalSpace os(model, frame, GetParam().type);
  int checked = 0;
  for (int t = 0; t < 40; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    computeDynamicCoefficients(model, data, q, v);
    if (!computeOperationalSpace(model, data, os)) continue;
    ++checked;
    const VectorX xddStar = test::randomVector(os.m, rng, 2.0);
    const VectorX gamma0 = test::randomVector(model.nv, rng, 5.0);
    const VectorX F = os.Lambda * xddStar + os.mu + os.p;
    const VectorX tau = os.J.transpose() * F + os.N.transpose() * gamma0;
    const VectorX qdd = aba(model, plant, q, v, tau);
    const VectorX xdd = os.J * qdd + os.h;
    // Conditioning of Λ amplifies round-off: relative to |Λ| |ẍ*|.
    EXPECT_LT((xdd - xddStar).norm(), 1e-7 * std::max(1.0, MatrixX(os.Lambda).norm()));
  }
  EXPECT_GT(checked, 10);
}

INSTANTIATE_TEST_SUITE_P(
    Robots, OperationalSpaceProperties,
    ::testing::Values(Case{"panda.urdf", "panda_link8", TaskType::Pose, "PandaPose"},
                      Case{"panda.urdf", "panda_link8", TaskType::Position, "PandaPosition"},
                      Case{"panda.urdf", "panda_link8", TaskType::Orientation, "PandaOrientation"},
                      Case{"puma560.urdf", "flange", TaskType::Pose, "Puma560Pose"},
                      Case{"puma560.urdf", "flange", TaskType::Position, "Puma560Position"},
                      Case{"space_robot.urdf", "left_hand", TaskType::Pose, "SpaceRobotPose"}),
    [](const auto& info) { return info.param.name; });

/// Λ = (J M⁻¹ Jᵀ)⁻¹ in long double from M: a reference independent of the code under test.
MatrixX referenceLambda(const MatrixX& J, const MatrixX& M) {
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const MatrixL Jl = J.cast<long double>();
  const MatrixL MinvJt = M.cast<long double>().ldlt().solve(MatrixL(Jl.transpose()));
  return MatrixL(Jl * MinvJt).fullPivLu().inverse().cast<double>();
}

/// The PUMA 560 with its reflected rotor inertia Jm·G² (shared/robots/README.md §1.4).
Model pumaWithRotors() {
  Model model = test::loadRobot("puma560.urdf");
  model.armature << 0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941;
  return model;
}

TEST(OperationalSpaceSingular, LambdaIsTheExactInverseWhereverTheJacobianHasFullRank) {
  // The PUMA without rotors has a wrist ~10⁴ times lighter than its shoulder, so J M⁻¹ Jᵀ is badly
  // conditioned at healthy poses; the kinematic test must not mistake that for a singularity.
  for (const bool rotors : {false, true}) {
    const Model model = rotors ? pumaWithRotors() : test::loadRobot("puma560.urdf");
    Data data(model);
    OperationalSpace os(model, model.frameIndex("flange"), TaskType::Pose);
    std::mt19937 rng(3);
    int fullRank = 0;
    double worst = 0.0, worstCondition = 0.0;
    for (int t = 0; t < 300; ++t) {
      const VectorX q = test::randomConfiguration(model, rng);
      computeDynamicCoefficients(model, data, q, VectorX::Zero(6));
      const bool regular = computeOperationalSpace(model, data, os);
      EXPECT_EQ(regular, os.inverse.minSingularValue() >= os.inverse.options().singularHigh);
      if (!regular) continue;
      ++fullRank;
      const MatrixX M = data.Minv.inverse();
      const MatrixX reference = referenceLambda(os.J, M);
      worst = std::max(worst, (MatrixX(os.Lambda) - reference).norm() / reference.norm());
      const Eigen::JacobiSVD<MatrixX> svd(MatrixX(os.LambdaInv));
      worstCondition =
          std::max(worstCondition, svd.singularValues()(0) / svd.singularValues()(os.m - 1));
    }
    EXPECT_GT(fullRank, 280) << "rotors " << rotors;  // singular poses are rare
    EXPECT_LT(worst, 1e-9) << "rotors " << rotors << ", cond(Λ⁻¹) up to " << worstCondition;
  }
}

TEST(OperationalSpaceSingular, PumaWristSingularityDropsOneDirectionWithABoundedLambda) {
  // q5 = 0 aligns joints 4 and 6: the 6-D task loses one rotational direction. The scaled
  // singular value is σ ≈ 0.8 q5 here, so the direction fades out over q5 ≈ 12 … 2.5 mrad; Λ's
  // rotational block stays within 5× its value at q5 = 20 mrad (with or without rotors) and
  // converges to the inverse restricted to the five remaining directions.
  for (const bool rotors : {false, true}) {
    const Model model = rotors ? pumaWithRotors() : test::loadRobot("puma560.urdf");
    Data data(model);
    OperationalSpace os(model, model.frameIndex("flange"), TaskType::Pose);
    const VectorX v = VectorX::Constant(6, 0.3);
    auto rotationalNorm = [&](double q5) {
      const VectorX q = (VectorX(6) << 0.1, 0.7, 2.5, 0.4, q5, -0.2).finished();
      computeDynamicCoefficients(model, data, q, v);
      computeOperationalSpace(model, data, os);
      return MatrixX(os.Lambda.bottomRightCorner(3, 3)).norm();
    };
    const double reference = rotationalNorm(0.02);
    double previous = rotationalNorm(0.03);
    for (double q5 = 0.03; q5 >= -0.03; q5 -= 1e-4) {
      const double norm = rotationalNorm(q5);
      ASSERT_TRUE(os.Lambda.allFinite() && os.mu.allFinite() && os.p.allFinite() &&
                  os.Jbar.allFinite() && os.N.allFinite())
          << "q5 = " << q5;
      EXPECT_LE(os.singularDirections, 1) << "q5 = " << q5;
      EXPECT_LE(norm, 5.0 * reference) << "q5 = " << q5 << ", rotors " << rotors;
      if (std::abs(q5) < 2e-3) {
        EXPECT_EQ(os.singularDirections, 1) << "q5 = " << q5;
      }
      // Continuous: a 0.1 mrad step changes ‖Λ_rot‖ by a fraction of the 20 mrad value.
      EXPECT_LT(std::abs(norm - previous), 0.25 * reference) << "q5 = " << q5;
      previous = norm;
    }
    // The torques of a bounded command are bounded at the singularity itself.
    rotationalNorm(0.0);
    const VectorX F = os.Lambda * VectorX::Constant(6, 1.0) + os.mu + os.p;
    EXPECT_TRUE((os.J.transpose() * F).allFinite());
  }
}

TEST(OperationalSpaceSingular, StretchedArmKeepsControlOfTheFreeDirection) {
  // The planar arm stretched along x cannot move its tip along x (and never along z); a command
  // along y, the direction that stays free, is still realised exactly.
  const Model model = test::loadRobot("planar3.urdf");
  Data data(model), plant(model);
  OperationalSpace os(model, model.frameIndex("tip"), TaskType::Position);
  const VectorX q = VectorX::Zero(3);
  const VectorX v = VectorX::Zero(3);
  computeDynamicCoefficients(model, data, q, v);
  EXPECT_FALSE(computeOperationalSpace(model, data, os));
  EXPECT_EQ(os.singularDirections, 2);
  EXPECT_TRUE(os.Lambda.allFinite());
  const VectorX command = Vector3(0.0, 1.0, 0.0);
  const VectorX tau = os.J.transpose() * (os.Lambda * command + os.mu + os.p);
  const VectorX xdd = os.J * aba(model, plant, q, v, tau) + os.h;
  EXPECT_NEAR(xdd.y(), 1.0, 1e-9);
  EXPECT_NEAR(xdd.x(), 0.0, 1e-9);  // the singular direction receives no force
}

TEST(OperationalSpaceSingular, TaskDirectionsNoJointMovesAreDropped) {
  // The planar arm cannot move its tip along z or rotate about x, y: a 6-D task has three
  // directions no joint moves.
  const Model model = test::loadRobot("planar3.urdf");
  Data data(model);
  OperationalSpace os(model, model.frameIndex("tip"), TaskType::Pose);
  const VectorX q = (VectorX(3) << 0.3, 0.6, -0.4).finished();
  computeDynamicCoefficients(model, data, q, VectorX::Zero(3));
  EXPECT_FALSE(computeOperationalSpace(model, data, os));
  EXPECT_EQ(os.singularDirections, 3);
  EXPECT_TRUE(os.Lambda.allFinite());
  EXPECT_LT((os.J * os.Jbar * os.J - os.J).norm(), 1e-8);  // still a generalized inverse on range J
}

}  // namespace
}  // namespace cosmos
