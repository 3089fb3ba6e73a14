// The generalized Jacobian and inertia of a free-floating base (abiko (1-7), the recursive form
// abiko (23-29)) against the block formulas of M, and the momentum identities along simulated
// unactuated-base runs of the 24-DOF space robot.
#include <gtest/gtest.h>

#include <random>

#include "core/crba.hpp"
#include "core/floating_base.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

Model spaceRobot() {
  Model model = test::loadRobot("space_robot.urdf");
  model.gravity.setZero();  // momentum is conserved only without external forces
  return model;
}

TEST(FloatingBase, GeneralizedJacobianMatchesTheBlockFormula) {
  // J*_m = J_m − J_b H_b⁻¹ H_bm and H* = H_m − H_bmᵀ H_b⁻¹ H_bm from an explicit inverse, against
  // the direct (Cholesky of the CRBA block) and the recursive (composite inertias) paths. Entries
  // are O(1) (metres, kilograms of the 400 kg base vs 2 kg links): 1e-12 absolute on J*, 1e-12
  // relative to |H*| on H*.
  std::mt19937 rng(11);
  std::mt19937 treeRng(3);
  for (const Model& model : {spaceRobot(), test::randomTree(treeRng, 15, true)}) {
    SCOPED_TRACE(model.name);
    Data data(model);
    FloatingBase direct(model), recursive(model);
    const int frame = static_cast<int>(model.frames.size()) - 1;
    const int n = model.nv - 6;
    Matrix6X J(6, model.nv), JstarDirect(6, n), JstarRecursive(6, n);
    for (int t = 0; t < 100; ++t) {
      const VectorX q = test::randomConfiguration(model, rng);
      forwardKinematics(model, data, q);
      computeJointJacobians(model, data);
      crba(model, data);
      frameJacobian(model, data, frame, J);
      const MatrixX HbInv = data.M.topLeftCorner(6, 6).inverse();
      const MatrixX Hbm = data.M.topRightCorner(6, n);
      const MatrixX expected = J.rightCols(n) - J.leftCols(6) * HbInv * Hbm;
      const MatrixX HstarExpected = data.M.bottomRightCorner(n, n) - Hbm.transpose() * HbInv * Hbm;

      computeGeneralizedBaseJacobian(model, data, direct);
      computeGeneralizedFrameJacobian(model, data, direct, frame, JstarDirect);
      computeGeneralizedInertia(model, data, direct);
      computeGeneralizedBaseJacobianRecursive(model, data, recursive);
      computeGeneralizedFrameJacobian(model, data, recursive, frame, JstarRecursive);
      computeGeneralizedInertia(model, data, recursive);

      EXPECT_LT((JstarDirect - expected).cwiseAbs().maxCoeff(), 1e-12) << "state " << t;
      EXPECT_LT((JstarRecursive - expected).cwiseAbs().maxCoeff(), 1e-12) << "state " << t;
      EXPECT_LT((recursive.JbStar - direct.JbStar).cwiseAbs().maxCoeff(), 1e-12);
      const double scale = HstarExpected.norm();
      EXPECT_LT((direct.Hstar - HstarExpected).norm(), 1e-12 * scale) << "state " << t;
      EXPECT_LT((recursive.Hstar - HstarExpected).norm(), 1e-12 * scale) << "state " << t;
    }
  }
}

TEST(FloatingBase, BaseVelocityOfTheGeneralizedJacobianCarriesNoMomentum) {
  // ẋ_b = J*_b φ̇ is the base motion with L_0 = 0 (abiko (2)): the total momentum vanishes.
  const Model model = spaceRobot();
  Data data(model);
  FloatingBase fb(model);
  std::mt19937 rng(4);
  const VectorX q = test::randomConfiguration(model, rng);
  VectorX v(model.nv);
  v.tail(fb.n) = test::randomVector(fb.n, rng);
  forwardKinematics(model, data, q);
  v.head<6>() = computeGeneralizedBaseJacobianRecursive(model, data, fb) * v.tail(fb.n);
  forwardKinematics(model, data, q, v);
  // Link momenta are O(10) kg·m/s; the sum cancels to round-off.
  EXPECT_LT(spatialMomentum(model, data).norm(), 1e-12);
}

// A free-floating run: zero gravity, no base wrench and no joint torque (the wrist links are so
// light that any torque sends them to their stops within a second, and a stop's impulse has no
// reaction on the base), from (q0, v0). Calls check(plant) after every step.
template <typename Check>
void runFreeFloating(const Model& model, Integrator integrator, const VectorX& q0,
                     const VectorX& v0, double duration, Check check) {
  PlantOptions options;
  options.dt = 1e-3;
  options.integrator = integrator;
  Plant plant(model, options);
  plant.reset(q0, v0);
  const VectorX zero = VectorX::Zero(model.nv);
  for (long k = 0, steps = std::lround(duration / options.dt); k < steps; ++k) {
    ASSERT_EQ(plant.step(zero), StepStatus::Ok);
    check(plant);
  }
  EXPECT_EQ(plant.limitStops(), 0);
}

TEST(FloatingBase, HandVelocityIsTheGeneralizedJacobianTimesJointRatesFromRest) {
  // Zero initial momentum: ẋ_e = J*_m φ̇ (abiko (4)) along the run. The residual is J_b H_b⁻¹ L_0,
  // the RK4 momentum drift: 2e-16 m/s over 2 s; bound 1e-9.
  const Model model = spaceRobot();
  const int frame = model.frameIndex("right_hand");
  ASSERT_GE(frame, 0);
  Data data(model);
  FloatingBase fb(model);
  std::mt19937 rng(2);
  const VectorX q0 = model.neutralConfiguration();
  VectorX v0(model.nv);
  v0.tail(fb.n) = test::randomVector(fb.n, rng, 0.05);
  forwardKinematics(model, data, q0);
  v0.head<6>() = computeGeneralizedBaseJacobianRecursive(model, data, fb) * v0.tail(fb.n);
  Matrix6X Jstar(6, fb.n);
  double worst = 0.0;
  long k = 0;
  runFreeFloating(model, Integrator::RungeKutta4, q0, v0, 2.0, [&](const Plant& plant) {
    if (++k % 50 != 0) return;
    forwardKinematics(model, data, plant.q(), plant.v());
    computeJointJacobians(model, data);
    computeGeneralizedBaseJacobianRecursive(model, data, fb);
    computeGeneralizedFrameJacobian(model, data, fb, frame, Jstar);
    const Motion predicted = Jstar * plant.v().tail(fb.n);
    worst = std::max(worst, (frameVelocity(model, data, frame) - predicted).norm());
  });
  EXPECT_LT(worst, 1e-9);
}

double momentumDrift(Integrator integrator) {
  // Random base twist and joint rates: nonzero momentum L(0); max_t |L(t) − L(0)| / |L(0)|.
  const Model model = spaceRobot();
  Data data(model);
  std::mt19937 rng(6);
  const VectorX q0 = model.neutralConfiguration();
  VectorX v0 = test::randomVector(model.nv, rng, 0.05);
  forwardKinematics(model, data, q0, v0);
  const Force L0 = spatialMomentum(model, data);
  double worst = 0.0;
  runFreeFloating(model, integrator, q0, v0, 10.0, [&](const Plant& plant) {
    forwardKinematics(model, data, plant.q(), plant.v());
    worst = std::max(worst, (spatialMomentum(model, data) - L0).norm());
  });
  return worst / L0.norm();
}

TEST(FloatingBase, RungeKutta4ConservesMomentum) {
  // Over 10 s at 1 ms the relative drift is 3e-13; bound 1e-10.
  EXPECT_LT(momentumDrift(Integrator::RungeKutta4), 1e-10);
}

TEST(FloatingBase, SemiImplicitEulerConservesMomentumToFirstOrder) {
  // Semi-implicit Euler is first order: its drift is O(dt), 3e-5 relative at 1 ms;
  // bound 1e-3.
  EXPECT_LT(momentumDrift(Integrator::SemiImplicitEuler), 1e-3);
}

TEST(FloatingBase, RejectsAModelWithoutAFloatingBase) {
  try {
    FloatingBase fb(test::loadRobot("panda.urdf"));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no floating root joint"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cosmos
