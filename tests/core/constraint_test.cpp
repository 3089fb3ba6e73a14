// Holonomic constraints and passive joints of the plant (core/constraint.hpp, core/simulator.hpp):
// the Schur-complement solution equals a direct solve of the KKT system; the drift stays bounded;
// a frictionless, unforced constrained arm keeps its kinetic energy (the constraint does no work,
// λᵀ J_c q̇ = 0); redundant constraints give the same motion and finite forces; a passive joint
// receives no torque and its commands are reported; a constraint acts over [from, until) only.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <random>
#include <stdexcept>

#include "core/constraint.hpp"
#include "core/energy.hpp"
#include "core/kinematics.hpp"
#include "core/operational_space.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

// A constraint holding `axes` of `frame` where it is at q.
PointConstraint holdHere(const Model& model, const VectorX& q, int frame,
                         std::array<bool, 6> axes) {
  Data data(model);
  forwardKinematics(model, data, q);
  const SE3 X = framePlacement(model, data, frame);
  PointConstraint c;
  c.frame = frame;
  c.axes = axes;
  c.position = X.p;
  c.orientation = Eigen::Quaterniond(X.R);
  return c;
}

// v projected onto the constraint-consistent velocities: (I − J_c⁺ J_c) v.
VectorX consistentVelocity(const Model& model, ConstraintSet& set, const VectorX& q,
                           const VectorX& v) {
  Data data(model);
  computeDynamicCoefficients(model, data, q, v);
  set.compute(model, data);
  MatrixX pinv(model.nv, set.rows());
  PseudoInverse(set.rows()).compute(set.Jc, pinv);
  return v - pinv * (set.Jc * v);
}

constexpr std::array<bool, 6> kX{true, false, false, false, false, false};
constexpr std::array<bool, 6> kPlane{false, false, true, true, true, false};  // z and two tilts

struct Case {
  std::string robot, frame;
  std::array<bool, 6> axes;
};

class ConstrainedDynamicsTest : public ::testing::TestWithParam<Case> {};

TEST_P(ConstrainedDynamicsTest, SchurComplementEqualsDirectKktSolve) {
  const Model model = test::loadRobot(GetParam().robot);
  const int frame = model.frameIndex(GetParam().frame);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    const VectorX tau = test::randomVector(model.nv, rng, 5.0);
    ConstraintSet set(model, {holdHere(model, q, frame, GetParam().axes)});
    Data data(model);
    computeDynamicCoefficients(model, data, q, v);
    set.compute(model, data);
    ConstrainedDynamics cd(model, set.rows());
    VectorX qdd(model.nv);
    ASSERT_TRUE(constrainedForwardDynamics(data, v, tau, set, 0.0, cd, qdd));
    // [M −J_cᵀ; J_c 0] [q̈; λ] = [τ − h; −J̇_c q̇] (mistry (1) with B = I).
    const int n = model.nv, k = set.rows();
    MatrixX K = MatrixX::Zero(n + k, n + k);
    K.topLeftCorner(n, n) = data.Minv.inverse();
    K.topRightCorner(n, k) = -set.Jc.transpose();
    K.bottomLeftCorner(k, n) = set.Jc;
    VectorX rhs(n + k);
    rhs << tau - data.nle, -set.JcDotV;
    const VectorX x = K.fullPivLu().solve(rhs);
    // Tolerances: round-off of an n + k system whose entries are O(1-10).
    EXPECT_LT((qdd - x.head(n)).norm(), 1e-9 * (1.0 + x.head(n).norm()));
    EXPECT_LT((cd.lambda - x.tail(k)).norm(), 1e-9 * (1.0 + x.tail(k).norm()));
    EXPECT_EQ(cd.rank, k);
    EXPECT_LT((set.Jc * qdd + set.JcDotV).norm(), 1e-9);  // J_c q̈ + J̇_c q̇ = 0
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ConstrainedDynamicsTest,
                         ::testing::Values(Case{"planar3.urdf", "tip", kX},
                                           Case{"panda.urdf", "panda_link8", kPlane}),
                         [](const auto& info) {
                           return info.param.robot.substr(0, info.param.robot.find('.'));
                         });

// The planar arm with its tip's x held, from q0 with a consistent velocity, under torque tau(t).
struct Run {
  double maxViolation = 0.0;    ///< max |φ| [m]
  double maxEnergyDrift = 0.0;  ///< max |T(t) − T(0)| / T(0)
};

Run runPlanar(Integrator integrator, double amplitude) {
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q0 = Vector3(0.3, 1.2, 1.0);
  PlantOptions options;
  options.integrator = integrator;
  options.constraints = {holdHere(model, q0, model.frameIndex("tip"), kX)};
  ConstraintSet set(model, options.constraints);
  const VectorX v0 = consistentVelocity(model, set, q0, Vector3(1.0, -1.0, 0.5));
  Plant plant(model, options);
  plant.reset(q0, v0);
  Data data(model);
  forwardKinematics(model, data, q0, v0);
  const double T0 = kineticEnergy(model, data, v0);
  Run run;
  for (int k = 0; k < 2000; ++k) {
    const double t = plant.time();
    const VectorX tau = amplitude * Vector3(std::sin(3 * t), std::cos(2 * t), std::sin(5 * t));
    EXPECT_EQ(plant.step(tau), StepStatus::Ok);
    forwardKinematics(model, data, plant.q(), plant.v());
    const double x = framePlacement(model, data, model.frameIndex("tip")).p.x();
    run.maxViolation =
        std::max(run.maxViolation, std::abs(x - options.constraints[0].position.x()));
    run.maxEnergyDrift =
        std::max(run.maxEnergyDrift, std::abs(kineticEnergy(model, data, plant.v()) - T0) / T0);
    EXPECT_TRUE(plant.constraintForces().allFinite());
    EXPECT_EQ(plant.limitStops(), 0) << "t = " << t;
  }
  return run;
}

TEST(ConstrainedPlant, DriftStaysBelowAMicrometreOverTwoSeconds) {
  // Baumgarte (ω = 50/s) and the projection after each step: below 1 µm whatever the integrator.
  for (Integrator integrator : {Integrator::SemiImplicitEuler, Integrator::RungeKutta4}) {
    EXPECT_LT(runPlanar(integrator, 1.0).maxViolation, 1e-6)
        << (integrator == Integrator::RungeKutta4 ? "RK4" : "Euler");
  }
}

TEST(ConstrainedPlant, ConstraintDoesNoWork) {
  // Unforced and frictionless, zero gravity torque (the joint axes are vertical): the kinetic
  // energy is conserved to RK4's accuracy (1e-8 relative at dt = 1 ms over 2 s).
  EXPECT_LT(runPlanar(Integrator::RungeKutta4, 0.0).maxEnergyDrift, 1e-8);
}

TEST(ConstrainedPlant, RedundantConstraintsGiveTheSameMotionAndFiniteForces) {
  const Model model = test::loadRobot("planar3.urdf");
  const int tip = model.frameIndex("tip");
  const VectorX q = Vector3(0.3, 1.2, 1.0), v = Vector3(0.2, -0.1, 0.3), tau = Vector3(1, -2, 3);
  Data data(model);
  computeDynamicCoefficients(model, data, q, v);
  auto solve = [&](const std::vector<PointConstraint>& list, VectorX& qdd, VectorX& force) {
    ConstraintSet set(model, list);
    set.compute(model, data);
    ConstrainedDynamics cd(model, set.rows());
    qdd.resize(model.nv);
    EXPECT_TRUE(constrainedForwardDynamics(data, v, tau, set, 0.0, cd, qdd));
    force = set.Jc.transpose() * cd.lambda;  // the joint torque of the constraint, J_cᵀ λ
    return cd.rank;
  };
  VectorX qdd1, f1, qdd2, f2, qdd3, f3;
  const PointConstraint x = holdHere(model, q, tip, kX);
  EXPECT_EQ(solve({x}, qdd1, f1), 1);
  EXPECT_EQ(solve({x, x}, qdd2, f2), 1);  // the same constraint twice
  // x, y, z: z is moved by no joint of the planar arm, a zero row of J_c.
  EXPECT_EQ(
      solve({x, holdHere(model, q, tip, {false, false, true, false, false, false})}, qdd3, f3), 1);
  EXPECT_LT((qdd2 - qdd1).norm(), 1e-9);
  EXPECT_LT((f2 - f1).norm(), 1e-9);
  EXPECT_LT((qdd3 - qdd1).norm(), 1e-9);
  EXPECT_LT((f3 - f1).norm(), 1e-9);
}

TEST(ConstrainedPlant, InvalidConstraintsAreRefused) {
  const Model model = test::loadRobot("planar3.urdf");
  PointConstraint c;
  c.frame = 99;
  EXPECT_THROW(ConstraintSet(model, {c}), std::invalid_argument);
  c.frame = model.frameIndex("tip");
  c.axes = {};
  try {
    ConstraintSet set(model, {c});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "constraint 0 on frame 'tip' holds no direction");
  }
  c.axes = kX;
  c.from = 1.0;
  c.until = 1.0;
  try {
    ConstraintSet set(model, {c});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "constraint 0 on frame 'tip' needs from < until");
  }
}

TEST(ConstraintSet, SelectsTheConstraintsActingAtTAndZeroesTheOthersRows) {
  // Two constraints on planar3's tip: x over [0.5, 1) s, y from 0 on. The rows of x are zero
  // outside [0.5, 1); select reports each change of the active set once.
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q = Vector3(0.3, 1.2, 1.0);
  const int tip = model.frameIndex("tip");
  PointConstraint x = holdHere(model, q, tip, kX);
  x.from = 0.5;
  x.until = 1.0;
  const PointConstraint y = holdHere(model, q, tip, {false, true, false, false, false, false});
  ConstraintSet set(model, {x, y});
  Data data(model);
  computeDynamicCoefficients(model, data, q, Vector3(0.1, 0.2, -0.3));
  EXPECT_FALSE(set.active(0));  // at t = 0
  EXPECT_TRUE(set.active(1));
  EXPECT_EQ(set.rows(), 2);
  EXPECT_EQ(set.activeRows(), 1);
  set.compute(model, data);
  EXPECT_EQ(set.Jc.row(0).norm(), 0.0);
  EXPECT_EQ(set.JcDotV[0], 0.0);
  EXPECT_GT(set.Jc.row(1).norm(), 0.1);
  EXPECT_FALSE(set.select(0.25));
  EXPECT_TRUE(set.select(0.5));
  EXPECT_EQ(set.activeRows(), 2);
  set.compute(model, data);
  EXPECT_GT(set.Jc.row(0).norm(), 0.1);
  EXPECT_FALSE(set.select(0.99));
  EXPECT_TRUE(set.select(1.0));
  EXPECT_EQ(set.activeRows(), 1);
  set.compute(model, data);
  EXPECT_EQ(set.Jc.row(0).norm(), 0.0);
}

TEST(ConstrainedPlant, ConstraintActsOnlyFromUntil) {
  // The tip's x held over [0.5, 1) s where the tip is at 0.5 s: before, the motion of the free
  // plant and λ = 0; during, x held (the impact at 0.5 s stops the tip's x, no pull back); after,
  // x free again and λ = 0.
  const Model model = test::loadRobot("planar3.urdf");
  const int tip = model.frameIndex("tip");
  const VectorX q0 = Vector3(0.3, 1.2, 1.0);
  PlantOptions options;
  Plant free(model, options);
  PointConstraint c;
  c.frame = tip;
  c.axes = kX;
  c.from = 0.5;
  c.until = 1.0;
  c.anchorOnActivation = true;
  options.constraints = {c};
  Plant plant(model, options);
  free.reset(q0, VectorX::Zero(3));
  plant.reset(q0, VectorX::Zero(3));
  Data data(model);
  double anchor = 0.0, heldMax = 0.0, lambdaMax = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = plant.time();
    const VectorX tau = Vector3(0.2 * std::cos(2 * t), -0.1, 0.05 * std::sin(3 * t));
    ASSERT_EQ(plant.step(tau), StepStatus::Ok) << "t = " << t;
    ASSERT_EQ(free.step(tau), StepStatus::Ok);
    ASSERT_TRUE(plant.q().allFinite() && plant.v().allFinite());
    ASSERT_TRUE(plant.constraintForces().allFinite());
    EXPECT_TRUE((plant.appliedTorque().cwiseAbs().array() <= model.effortLimit.array()).all());
    forwardKinematics(model, data, plant.q());
    const double x = framePlacement(model, data, tip).p.x();
    const double midpoint = t + 0.5 * options.dt;
    if (midpoint < 0.5) {
      EXPECT_LT((plant.q() - free.q()).norm(), 1e-9) << "t = " << t;
      EXPECT_LT(plant.constraintForces().norm(), 1e-9) << "t = " << t;
      anchor = x;
    } else if (midpoint < 1.0) {
      heldMax = std::max(heldMax, std::abs(x - anchor));
      lambdaMax = std::max(lambdaMax, plant.constraintForces().norm());
    } else {
      EXPECT_LT(plant.constraintForces().norm(), 1e-9) << "t = " << t;
    }
  }
  forwardKinematics(model, data, q0);
  EXPECT_GT(std::abs(anchor - framePlacement(model, data, tip).p.x()), 1e-3);  // it moved before
  EXPECT_LT(heldMax, 1e-6);    // the x at activation, not the constraint's given position
  EXPECT_GT(lambdaMax, 1e-3);  // the constraint carried load
  forwardKinematics(model, data, plant.q());
  EXPECT_GT(std::abs(framePlacement(model, data, tip).p.x() - anchor), 1e-3);  // released
  EXPECT_EQ(plant.limitStops(), 0);
}

TEST(PassiveJoints, ReceiveNoTorqueAndTheCommandIsReported) {
  const Model model = test::loadRobot("planar3.urdf");
  PlantOptions options;
  options.passiveJoints = {2};
  Plant plant(model, options);
  plant.reset(Vector3(0.1, 0.2, 0.3), VectorX::Zero(3));
  ASSERT_EQ(plant.step(Vector3(1.0, 2.0, 3.0)), StepStatus::Ok);
  EXPECT_EQ(plant.appliedTorque(), Vector3(1.0, 2.0, 0.0));
  ASSERT_EQ(plant.step(Vector3(1.0, 2.0, -4.0)), StepStatus::Ok);
  ASSERT_EQ(plant.step(Vector3(1.0, 2.0, 1e-12)), StepStatus::Ok);  // round-off: not counted
  EXPECT_EQ(plant.passiveCommands(), 2);
  EXPECT_EQ(plant.maxPassiveCommand(), 4.0);
  options.passiveJoints = {3};
  EXPECT_THROW(Plant(model, options), std::invalid_argument);
}

}  // namespace
}  // namespace cosmos
