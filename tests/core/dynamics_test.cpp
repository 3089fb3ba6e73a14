// Consistency of the rigid-body algorithms with each other and with finite differences, on every
// bundled robot and on random trees; published reference values for the PUMA 560.
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "core/aba.hpp"
#include "core/crba.hpp"
#include "core/energy.hpp"
#include "core/jacobian.hpp"
#include "core/joint_drives.hpp"
#include "core/kinematics.hpp"
#include "core/minverse.hpp"
#include "core/rnea.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

using test::NamedModel;

std::vector<NamedModel> allModels() {
  std::vector<NamedModel> models = test::bundledRobots();
  models.push_back({"random_tree", [] {
                      std::mt19937 rng(11);
                      return test::randomTree(rng, 12, false);
                    }});
  models.push_back({"random_floating_tree", [] {
                      std::mt19937 rng(12);
                      return test::randomTree(rng, 9, true);
                    }});
  return models;
}

class Dynamics : public ::testing::TestWithParam<NamedModel> {
 protected:
  void SetUp() override { model = GetParam().make(); }
  Model model;
  std::mt19937 rng{42};
  static constexpr int kStates = 20;

  // Relative tolerance against the size of the quantity.
  static double relErr(const MatrixX& a, const MatrixX& b) {
    return (a - b).norm() / std::max(1.0, b.norm());
  }
};

TEST_P(Dynamics, CrbaEqualsRneaColumns) {
  Data data(model);
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX zero = VectorX::Zero(model.nv);
    const MatrixX M = crba(model, data, q);
    const VectorX g = rnea(model, data, q, zero, zero);
    for (int k = 0; k < model.nv; ++k) {
      const VectorX column = rnea(model, data, q, zero, VectorX::Unit(model.nv, k)) - g;
      // The same sums in another order; the space robot's 400 kg base against gram-scale wrist
      // terms costs a few digits.
      EXPECT_LT(relErr(M.col(k), column), 1e-11) << "column " << k;
    }
    EXPECT_LT(relErr(M, M.transpose()), 1e-15);
  }
}

TEST_P(Dynamics, ForwardMotionOnHeldPlacementsIsForwardKinematics) {
  // forwardMotion at the placements of forwardKinematics(q) (the velocity products' many unit
  // velocities at one q, core/controller.cpp): the same operations, so bit for bit the same.
  Data full(model), held(model);
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    forwardKinematics(model, held, q);
    for (int k = 0; k < 3; ++k) {
      const VectorX v = test::randomVector(model.nv, rng);
      const VectorX a = test::randomVector(model.nv, rng);
      forwardKinematics(model, full, q, v, a);
      forwardMotion(model, held, v, a);
      for (int i = 0; i < model.nbodies; ++i) {
        EXPECT_EQ(held.v[i], full.v[i]) << "body " << i;
        EXPECT_EQ(held.a[i], full.a[i]) << "body " << i;
        EXPECT_EQ(held.oMi[i].p, full.oMi[i].p) << "body " << i;
      }
    }
  }
}

TEST_P(Dynamics, AbaInvertsRnea) {
  Data data(model);
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    const VectorX tau = test::randomVector(model.nv, rng, 10.0);
    const VectorX qdd = aba(model, data, q, v, tau);
    // Round-off grows with the conditioning of M (the space robot's base is 400 kg, its wrists
    // a few grams·m²): 1e-9 relative.
    EXPECT_LT(relErr(rnea(model, data, q, v, qdd), tau), 1e-9);
  }
}

TEST_P(Dynamics, MinverseInvertsCrba) {
  Data data(model);
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const MatrixX M = crba(model, data, q);
    const MatrixX Minv = computeMinverse(model, data, q);
    EXPECT_LT((Minv * M - MatrixX::Identity(model.nv, model.nv)).norm(), 1e-9);
    EXPECT_LT(relErr(Minv, M.inverse()), 1e-9);
  }
}

TEST_P(Dynamics, NonlinearEffectsAndGravityAreRneaSpecialCases) {
  Data data(model);
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    const VectorX zero = VectorX::Zero(model.nv);
    const VectorX nle = nonLinearEffects(model, data, q, v);
    EXPECT_LT(relErr(nle, rnea(model, data, q, v, zero)), 1e-14);
    const VectorX g = computeGeneralizedGravity(model, data, q);
    EXPECT_LT(relErr(g, rnea(model, data, q, zero, zero)), 1e-14);
    // ABA with τ = C q̇ + g gives q̈ = 0.
    EXPECT_LT(aba(model, data, q, v, nle).norm(), 1e-9);
    // The fused sweep from the kinematics of forwardKinematics(q, v, 0) gives both at once.
    data.nle.setZero();
    data.g.setZero();
    forwardKinematics(model, data, q, v, zero);
    computeNonLinearEffectsAndGravity(model, data);
    EXPECT_LT(relErr(data.nle, nle), 1e-13);
    EXPECT_LT(relErr(data.g, g), 1e-13);
  }
}

// Frame pose at q ⊕ t v.
SE3 framePoseAlong(const Model& model, Data& data, const VectorX& q, const VectorX& v, double t,
                   int frame) {
  VectorX qt(model.nq);
  integrate(model, q, t * v, qt);
  forwardKinematics(model, data, qt);
  return framePlacement(model, data, frame);
}

TEST_P(Dynamics, FrameJacobianMatchesFiniteDifferences) {
  Data data(model);
  Matrix6X J(6, model.nv), Jfk(6, model.nv);
  const double eps = 1e-6;
  for (std::size_t f = 0; f < model.frames.size(); f += 3) {
    const int frame = static_cast<int>(f);
    const VectorX q = test::randomConfiguration(model, rng);
    computeJointJacobians(model, data, q);
    frameJacobian(model, data, frame, J);
    computeFrameJacobian(model, data, q, frame, Jfk);
    EXPECT_LT((J - Jfk).norm(), 1e-13);
    for (int k = 0; k < model.nv; ++k) {
      const VectorX e = VectorX::Unit(model.nv, k);
      const SE3 Xp = framePoseAlong(model, data, q, e, eps, frame);
      const SE3 Xm = framePoseAlong(model, data, q, e, -eps, frame);
      const Vector3 dp = (Xp.p - Xm.p) / (2 * eps);
      const Eigen::AngleAxisd dR(Xp.R * Xm.R.transpose());
      const Vector3 w = dR.angle() * dR.axis() / (2 * eps);
      // Central differences: O(ε²) truncation, O(1e-16/ε) round-off.
      EXPECT_LT((dp - J.col(k).head<3>()).norm(), 1e-7) << "frame " << model.frames[f].name;
      EXPECT_LT((w - J.col(k).tail<3>()).norm(), 1e-7) << "frame " << model.frames[f].name;
    }
  }
}

TEST_P(Dynamics, JdotQdotMatchesFiniteDifferences) {
  Data data(model);
  Matrix6X Jp(6, model.nv), Jm(6, model.nv);
  const double eps = 1e-6;
  const int frame = static_cast<int>(model.frames.size()) - 1;
  for (int t = 0; t < 5; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    VectorX qt(model.nq);
    integrate(model, q, eps * v, qt);
    computeFrameJacobian(model, data, qt, frame, Jp);
    integrate(model, q, -eps * v, qt);
    computeFrameJacobian(model, data, qt, frame, Jm);
    const Vector6 fd = (Jp - Jm) * v / (2 * eps);
    forwardKinematics(model, data, q, v, VectorX::Zero(model.nv));
    const Motion h = frameClassicalAcceleration(model, data, frame);
    EXPECT_LT((h - fd).norm(), 1e-6 * std::max(1.0, fd.norm()));
    // The velocity is J q̇.
    computeFrameJacobian(model, data, q, frame, Jp);
    forwardKinematics(model, data, q, v);
    EXPECT_LT((frameVelocity(model, data, frame) - Jp * v).norm(), 1e-12);
  }
}

TEST_P(Dynamics, EnergyRateEqualsTorquePower) {
  Data data(model);
  const double eps = 1e-6;
  auto energy = [&](const VectorX& q, const VectorX& v) {
    forwardKinematics(model, data, q, v);
    return kineticEnergy(model, data, v) + potentialEnergy(model, data);
  };
  for (int t = 0; t < kStates; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    const VectorX tau = test::randomVector(model.nv, rng, 5.0);
    const VectorX qdd = aba(model, data, q, v, tau);
    VectorX qp(model.nq), qm(model.nq);
    integrate(model, q, eps * v, qp);
    integrate(model, q, -eps * v, qm);
    const double dE = (energy(qp, v + eps * qdd) - energy(qm, v - eps * qdd)) / (2 * eps);
    const double power = tau.dot(v);
    // Truncation O(ε²·|E'''|) plus round-off |E|·1e-16/ε: 1e-6 relative to the larger scale.
    const double scale = std::max({1.0, std::abs(power), std::abs(energy(q, v))});
    EXPECT_NEAR(dE, power, 1e-6 * scale);
    // T = ½ q̇ᵀ M q̇ as well.
    forwardKinematics(model, data, q, v);
    EXPECT_NEAR(kineticEnergy(model, data, v), 0.5 * v.dot(crba(model, data, q) * v),
                1e-12 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, Dynamics, ::testing::ValuesIn(allModels()),
                         [](const auto& info) { return info.param.name; });

TEST(DynamicsArmature, RotorInertiaEntersEveryAlgorithmAlike) {
  Model model = test::loadRobot("panda.urdf");
  for (int k = 0; k < model.nv; ++k) model.armature[k] = 0.1 * (k + 1);
  Data data(model);
  std::mt19937 rng(3);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng);
  const VectorX tau = test::randomVector(model.nv, rng, 10.0);
  const MatrixX M = crba(model, data, q);
  const VectorX nle = nonLinearEffects(model, data, q, v);
  const VectorX qdd = aba(model, data, q, v, tau);
  EXPECT_LT((M * qdd + nle - tau).norm(), 1e-10);
  EXPECT_LT((computeMinverse(model, data, q) * M - MatrixX::Identity(7, 7)).norm(), 1e-10);
  EXPECT_LT((rnea(model, data, q, v, qdd) - tau).norm(), 1e-10);
}

// Published values: the Robotics Toolbox test values at qn = (0, π/4, π, 0, π/4, 0), quoted in
// shared/robots/README.md §3, and the forward kinematics table of §1.2.
class Puma560Reference : public ::testing::Test {
 protected:
  Model model = test::loadRobot("puma560.urdf");
  Data data{model};
  VectorX qn = (VectorX(6) << 0, M_PI / 4, M_PI, 0, M_PI / 4, 0).finished();
};

TEST_F(Puma560Reference, GravityLoad) {
  const VectorX g = computeGeneralizedGravity(model, data, qn);
  const VectorX expected = (VectorX(6) << 0, 31.6399, 6.0351, 0, 0.0283, 0).finished();
  EXPECT_LT((g - expected).cwiseAbs().maxCoeff(), 5e-5);  // the toolbox prints 4 decimals
  const VectorX gz = computeGeneralizedGravity(model, data, VectorX::Zero(6));
  EXPECT_LT((gz - (VectorX(6) << 0, 37.4837, 0.2489, 0, 0, 0).finished()).cwiseAbs().maxCoeff(),
            5e-5);
}

TEST_F(Puma560Reference, InertiaWithRotorsOfThePreset) {
  // The "puma560" drives reproduce the data sheet's reflected columns Jm·G² and B·G²
  // (shared/robots/README.md §1.4, 4 printed decimals) and Corke's inertia(qn) with rotors.
  const std::optional<JointDrives> drives = jointDrivesPreset("puma560");
  ASSERT_TRUE(drives);
  const VectorX reflected =
      (VectorX(6) << 0.7840, 2.3248, 0.5769, 0.1908, 0.1707, 0.1941).finished();
  EXPECT_LT((drives->armature - reflected).cwiseAbs().maxCoeff(), 5e-5);
  const VectorX viscous = (VectorX(6) << 5.802, 9.497, 3.980, 0.412, 0.427, 0.216).finished();
  EXPECT_LT((drives->viscousFriction - viscous).cwiseAbs().maxCoeff(), 5e-4);  // 3 decimals
  model.armature = drives->armature;
  const MatrixX M = crba(model, data, qn);
  const VectorX diag = (VectorX(6) << 3.6594, 4.4137, 0.9378, 0.1925, 0.1713, 0.1941).finished();
  EXPECT_LT((M.diagonal() - diag).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(M(0, 1), -0.4044, 5e-5);
  EXPECT_FALSE(jointDrivesPreset("puma"));
}

TEST_F(Puma560Reference, RigidBodyInertiaDiagonal) {
  const MatrixX M = crba(model, data, qn);
  const VectorX diag = (VectorX(6) << 2.8754, 2.0889, 0.3610, 0.00174, 0.00064, 0.00004).finished();
  // The data sheet rounds M11 = 2.875345 up to 2.8754: 1e-4.
  EXPECT_LT((M.diagonal() - diag).cwiseAbs().maxCoeff(), 1e-4);
}

TEST_F(Puma560Reference, FlangePoses) {
  const int flange = model.frameIndex("flange");
  ASSERT_GE(flange, 0);
  struct Pose {
    VectorX q;
    Vector3 p;
  };
  const std::vector<Pose> poses = {
      {VectorX::Zero(6), Vector3(0.4521, -0.15005, 1.16005)},
      {(VectorX(6) << 0, M_PI / 2, -M_PI / 2, 0, 0, 0).finished(),
       Vector3(0.0203, -0.15005, 1.59185)},
      {qn, Vector3(0.65255, -0.15005, 0.65765)},
  };
  for (const Pose& pose : poses) {
    forwardKinematics(model, data, pose.q);
    // The table prints 5 decimals.
    EXPECT_LT((framePlacement(model, data, flange).p - pose.p).norm(), 1e-5);
  }
  // At qn the flange z axis points along +x of the world.
  forwardKinematics(model, data, qn);
  EXPECT_LT((framePlacement(model, data, flange).R.col(2) - Vector3::UnitX()).norm(), 1e-12);
}

TEST(PandaReference, ReadyPose) {
  // shared/robots/README.md §4.2: the flange and grasp target at the ready pose.
  const Model model = test::loadRobot("panda_hand.urdf");
  Data data(model);
  const VectorX q = (VectorX(7) << 0, -0.785, 0, -2.356, 0, 1.571, 0.785).finished();
  forwardKinematics(model, data, q);
  EXPECT_LT((framePlacement(model, data, model.frameIndex("panda_link8")).p -
             Vector3(0.30702, 0, 0.59027))
                .norm(),
            1e-5);  // 5 printed decimals
  EXPECT_LT((framePlacement(model, data, model.frameIndex("panda_grasptarget")).p -
             Vector3(0.30702, 0, 0.48527))
                .norm(),
            1e-5);
}

TEST(CenterOfMass, FloatingRobotMomentumFreeMotion) {
  // With no gravity and no torques, a free-floating robot's centre of mass does not accelerate.
  Model model = test::loadRobot("space_robot.urdf");
  model.gravity.setZero();
  Data data(model);
  std::mt19937 rng(9);
  const VectorX q = test::randomConfiguration(model, rng);
  const VectorX v = test::randomVector(model.nv, rng, 0.3);
  const VectorX qdd = aba(model, data, q, v, VectorX::Zero(model.nv));
  // c(t) along q ⊕ t v with v̇ = q̈: second central difference.
  const double eps = 1e-4;
  auto com = [&](double t) {
    VectorX qt(model.nq);
    integrate(model, q, t * v + 0.5 * t * t * qdd, qt);
    forwardKinematics(model, data, qt);
    return centerOfMass(model, data);
  };
  // Momentum conservation: d/dt (m ċ) = 0, and the base moves, so ċ ≠ 0 is not the test.
  const Vector3 cddot = (com(eps) - 2 * com(0) + com(-eps)) / (eps * eps);
  EXPECT_LT(cddot.norm(), 1e-4);  // O(ε²) truncation of a second difference, 1e-8/ε² round-off
  EXPECT_NEAR(totalMass(model), 481.0, 1.0);
}

// check(model, data), which the algorithms assert in debug builds: a Data built from the model
// passes, one built from another robot, or with one buffer resized, does not.
TEST(DataCheck, HoldsOnlyForTheModelsOwnWorkspace) {
  const Model panda = test::loadRobot("panda.urdf");
  const Model puma = test::loadRobot("puma560.urdf");
  Data data(panda);
  EXPECT_TRUE(check(panda, data));
  EXPECT_FALSE(check(puma, data));
  EXPECT_FALSE(check(panda, Data(puma)));
  data.Minv.resize(panda.nv - 1, panda.nv);
  EXPECT_FALSE(check(panda, data));
  Data fewerFrames(panda);
  fewerFrames.oMf.pop_back();
  EXPECT_FALSE(check(panda, fewerFrames));
}

}  // namespace
}  // namespace cosmos
