// The constrained and underactuated laws of Mistry & Righetti (core/mistry_controllers.hpp),
// checked against the constrained plant dynamics (core/constraint.hpp) rather than against
// themselves: every law gives the task the reference acceleration; FAR and UACF move the joints as
// FA does; the passive joint's torque is zero; FAR's torque is never larger than FA's; without
// constraints and passive joints FA is the Gauss law; the projector identities (6, 9, 37); the
// Fig. 8 posture is Singular for UACF only; the two-task forms (21-22) keep the primary task; a
// constraint outside its [from, until) leaves each law as it is without it, and in closed loop
// contact is made and released with λ = 0 outside.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <memory>
#include <random>

#include "core/constraint.hpp"
#include "core/controller_factory.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/mistry_controllers.hpp"
#include "core/operational_space.hpp"
#include "core/simulator.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

constexpr std::array<bool, 6> kX{true, false, false, false, false, false};
constexpr std::array<bool, 6> kY{false, true, false, false, false, false};

// The §IV setup: planar3, tip x held at its value at q, task = tip y, joint 3 passive if asked.
ControllerConfig planarConfig(const Model& model, const VectorX& q, bool passive) {
  Data data(model);
  forwardKinematics(model, data, q);
  ControllerConfig config;
  config.frame = model.frameIndex("tip");
  config.task = TaskType::Position;
  config.alpha = 0.0;
  config.Kqd = VectorX::Zero(model.nv);
  PointConstraint c;
  c.frame = config.frame;
  c.axes = kX;
  c.position = framePlacement(model, data, c.frame).p;
  config.constrained.constraints = {c};
  config.constrained.taskAxes = kY;
  if (passive) config.constrained.passiveJoints = {2};
  return config;
}

// The plant's q̈ (no Baumgarte) under τ with the passive joints' torque removed, and ẍ of the tip.
struct Response {
  VectorX qdd;
  Vector3 xdd;
};
Response respond(const Model& model, const ControllerConfig& config, const VectorX& q,
                 const VectorX& v, VectorX tau) {
  for (int j : config.constrained.passiveJoints) tau[j] = 0.0;
  Data data(model);
  computeDynamicCoefficients(model, data, q, v);
  ConstraintSet set(model, config.constrained.constraints);
  set.compute(model, data);
  ConstrainedDynamics cd(model, set.rows());
  Response r{VectorX(model.nv), Vector3::Zero()};
  EXPECT_TRUE(constrainedForwardDynamics(data, v, tau, set, 0.0, cd, r.qdd));
  Matrix6X J(6, model.nv);
  frameJacobian(model, data, config.frame, J);
  const Motion Jdv = frameClassicalAcceleration(model, data, config.frame);
  r.xdd = J.topRows<3>() * r.qdd + Jdv.head<3>();
  return r;
}

// The tip's reference acceleration ẍ_r = K_p (x_d − x) − K_d ẋ for a target 1 m lower.
TaskReference lower(const Model& model, const VectorX& q) {
  Data data(model);
  forwardKinematics(model, data, q);
  TaskReference ref;
  ref.p = framePlacement(model, data, model.frameIndex("tip")).p - Vector3(0.0, 1.0, 0.0);
  return ref;
}

double referenceY(const ControllerConfig& config, const Model& model, const VectorX& q,
                  const VectorX& v, const TaskReference& ref) {
  Data data(model);
  forwardKinematics(model, data, q, v);
  const TaskState x = measureTask(model, data, config.frame);
  TaskVector xr(3);
  referenceAcceleration(ref, x, config.gains, TaskType::Position, xr);
  return xr[1];
}

TEST(MistryControllers, EveryLawGivesTheTaskItsReferenceAcceleration) {
  const Model model = test::loadRobot("planar3.urdf");
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorX q = Vector3(0.2, 1.0, 1.2) + test::randomVector(3, rng, 0.4);
    const TaskReference ref = lower(model, q);
    for (bool passive : {false, true}) {
      const ControllerConfig config = planarConfig(model, q, passive);
      ConstraintSet set(model, config.constrained.constraints);
      // A velocity consistent with the constraint: the null space of J_c.
      Data data(model);
      computeDynamicCoefficients(model, data, q, VectorX::Zero(3));
      set.compute(model, data);
      const VectorX v = (MatrixX::Identity(3, 3) -
                         set.Jc.transpose() * (set.Jc * set.Jc.transpose()).inverse() * set.Jc) *
                        test::randomVector(3, rng);
      const double target = referenceY(config, model, q, v, ref);
      VectorX tauFA(3);
      Response fa;
      for (const std::string& name : mistryControllerNames()) {
        if (passive && (name == "fa" || name == "far")) continue;
        SCOPED_TRACE(name + (passive ? " passive" : ""));
        const auto law = makeController(name, model, config);
        law->reset(q, v);
        VectorX tau(3);
        EXPECT_EQ(law->computeTorque(q, v, ref, VectorX(), tau), ControlStatus::Ok);
        const Response r = respond(model, config, q, v, tau);
        // Tolerance: round-off through (P M P)⁺ and Λ_c, O(1) quantities.
        EXPECT_NEAR(r.xdd.y(), target, 1e-8);
        if (passive) {
          EXPECT_LE(std::abs(tau[2]), 1e-9);
        }
        if (name == "fa") {
          tauFA = tau;
          fa = r;
        }
        if (!passive && name == "far") {
          EXPECT_LT((r.qdd - fa.qdd).norm(), 1e-8);  // the motion of FA (14)
          EXPECT_LE(tau.norm(), tauFA.norm() + 1e-12);
        }
        if (passive && name == "uacf") {
          // The motion of the fully actuated FA (26): compare with FA without passive joint.
          const ControllerConfig full = planarConfig(model, q, false);
          const auto faLaw = makeController("fa", model, full);
          faLaw->reset(q, v);
          VectorX tauFull(3);
          faLaw->computeTorque(q, v, ref, VectorX(), tauFull);
          EXPECT_LT((r.qdd - respond(model, full, q, v, tauFull).qdd).norm(), 1e-8);
        }
      }
    }
  }
}

TEST(MistryControllers, UnconstrainedFullyActuatedFaIsTheGaussLaw) {
  const Model model = test::loadRobot("panda.urdf");
  ControllerConfig config;
  config.frame = model.frameIndex("panda_link8");
  config.task = TaskType::Pose;
  std::mt19937 rng(4);
  TaskReference ref;
  ref.p = Vector3(0.4, 0.1, 0.5);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    const auto fa = makeController("fa", model, config);
    const auto gauss = makeController("gauss", model, config);
    VectorX tauFa(model.nv), tauGauss(model.nv);
    fa->reset(q, v);
    gauss->reset(q, v);
    fa->computeTorque(q, v, ref, VectorX(), tauFa);
    gauss->computeTorque(q, v, ref, VectorX(), tauGauss);
    EXPECT_LT((tauFa - tauGauss).norm(), 1e-7 * (1.0 + tauGauss.norm()));
  }
}

TEST(MistryControllers, ProjectorIdentities) {
  // P = Pᵀ = P², P J_cᵀ = 0 (6); M_c⁻¹ P from (P M P)⁺ equals the inverse of M_c = P M + I − P
  // times P (9, 37). The Panda with its hand held in a plane (z and two tilts).
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(9);
  const VectorX q = test::randomConfiguration(model, rng);
  Data data(model);
  forwardKinematics(model, data, q);
  ControllerConfig config;
  config.frame = model.frameIndex("panda_link8");
  config.task = TaskType::Pose;
  PointConstraint c;
  c.frame = config.frame;
  c.axes = {false, false, true, true, true, false};
  c.position = framePlacement(model, data, c.frame).p;
  c.orientation = Eigen::Quaterniond(framePlacement(model, data, c.frame).R);
  config.constrained.constraints = {c};
  config.constrained.taskAxes = {true, true, false, false, false, true};
  FullyActuated fa(model, config);
  fa.reset(q, VectorX::Zero(model.nv));
  const MatrixX& P = fa.projector();
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_LT((P * P - P).norm(), 1e-12);
  ConstraintSet set(model, {c});
  computeDynamicCoefficients(model, data, q, VectorX::Zero(model.nv));
  set.compute(model, data);
  EXPECT_LT((P * set.Jc.transpose()).norm(), 1e-12);
  const MatrixX M = fa.data().M;
  const MatrixX I = MatrixX::Identity(model.nv, model.nv);
  const MatrixX McInvP = (P * M + I - P).inverse() * P;
  const ConstrainedTaskSpace& t = fa.taskSpace();
  EXPECT_LT((t.JMcInvP - t.J * McInvP).norm(), 1e-9 * McInvP.norm());
}

TEST(MistryControllers, Figure8PostureIsSingularForUacfOnly) {
  // Link 3 along x (q₁ + q₂ + q₃ = 0): the constraint force along x at the tip passes through
  // joint 3 and gives it no torque, so P B loses rank; the other laws move through it.
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q = Vector3(1.2, -2.0, 0.8);
  const VectorX v = Vector3(0.1, -0.2, 0.05);
  const ControllerConfig config = planarConfig(model, q, true);
  const TaskReference ref = lower(model, q);
  for (const std::string name : {"uan", "uacf", "uapn"}) {
    SCOPED_TRACE(name);
    const auto law = makeController(name, model, config);
    law->reset(q, v);
    VectorX tau(3);
    const ControlStatus status = law->computeTorque(q, v, ref, VectorX(), tau);
    EXPECT_TRUE(tau.allFinite());
    EXPECT_LT(tau.norm(), 1e4);  // bounded: the faded pseudo-inverse (pseudo_inverse.hpp)
    if (name == "uacf") {
      EXPECT_EQ(status, ControlStatus::Singular);
    } else {
      EXPECT_EQ(status, ControlStatus::Ok);
      EXPECT_NEAR(respond(model, config, q, v, tau).xdd.y(), referenceY(config, model, q, v, ref),
                  1e-8);
    }
  }
}

TEST(MistryControllers, TwoTasksKeepThePrimaryTask) {
  // Unconstrained planar3, primary tip y, secondary tip x (mistry §IV, Figs. 4-7): FA is (21),
  // UAN with joint 3 passive is (22). The primary gets its reference acceleration whatever the
  // secondary asks; the passive joint gets no torque.
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q = Vector3(0.3, 1.1, 0.9), v = Vector3(0.2, -0.3, 0.1);
  TaskReference ref = lower(model, q);
  ref.p.x() += 0.5;
  for (const std::string name : {"fa", "uan"}) {
    ControllerConfig config = planarConfig(model, q, name == "uan");
    config.constrained.constraints.clear();
    config.constrained.secondaryAxes = kX;
    const auto law = makeController(name, model, config);
    law->reset(q, v);
    VectorX tau(3);
    EXPECT_EQ(law->computeTorque(q, v, ref, VectorX(), tau), ControlStatus::Ok) << name;
    const Response r = respond(model, config, q, v, tau);
    EXPECT_NEAR(r.xdd.y(), referenceY(config, model, q, v, ref), 1e-8) << name;
    if (name == "uan") {
      EXPECT_LE(std::abs(tau[2]), 1e-9);
    }
  }
}

// τ of `law` at (q, v) at time t: the constraints of t, then a coefficient pass and the servo.
VectorX torqueAt(Controller& law, double t, const VectorX& q, const VectorX& v,
                 const TaskReference& ref, ControlStatus& status) {
  law.activateConstraints(t);
  law.updateCoefficients(q, v);
  VectorX tau(q.size());
  status = law.computeTorque(q, v, ref, VectorX(), tau);
  return tau;
}

TEST(MistryControllers, AConstraintOutsideFromUntilLeavesTheLawWithoutIt) {
  // The tip's x held over [1, 2) s only: before and after, each law's torque is the law's without
  // the constraint; during, the law's with it held at all times. Same code path, so equal to
  // round-off (1e-12 on torques of O(10) N·m).
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q = Vector3(0.4, 1.1, 0.9), v = Vector3(0.2, -0.3, 0.1);
  const TaskReference ref = lower(model, q);
  for (bool passive : {false, true}) {
    const ControllerConfig held = planarConfig(model, q, passive);
    ControllerConfig timed = held, free = held;
    timed.constrained.constraints[0].from = 1.0;
    timed.constrained.constraints[0].until = 2.0;
    free.constrained.constraints.clear();
    for (const std::string& name : mistryControllerNames()) {
      SCOPED_TRACE(name + (passive ? " passive" : ""));
      const auto law = makeController(name, model, timed);
      const auto withIt = makeController(name, model, held);
      const auto without = makeController(name, model, free);
      law->reset(q, v);
      withIt->reset(q, v);
      without->reset(q, v);
      ControlStatus status, reference;
      const VectorX tauFree = torqueAt(*without, 0.0, q, v, ref, reference);
      const VectorX tauHeld = torqueAt(*withIt, 0.0, q, v, ref, reference);
      ASSERT_GT((tauFree - tauHeld).norm(), 1e-3);  // the constraint matters here
      for (const double t : {0.0, 0.5, 1.0, 1.5, 1.999, 2.0, 3.0}) {
        const bool acts = t >= 1.0 && t < 2.0;
        const VectorX tau = torqueAt(*law, t, q, v, ref, status);
        EXPECT_LT((tau - (acts ? tauHeld : tauFree)).norm(), 1e-12) << "t = " << t;
        EXPECT_TRUE(tau.allFinite());
      }
      EXPECT_TRUE(law->activateConstraints(1.0));  // made: the coefficients are due
      EXPECT_FALSE(law->activateConstraints(1.5));
      EXPECT_TRUE(law->activateConstraints(2.0));  // released
    }
  }
}

TEST(MistryControllers, ATaskRowTheActiveConstraintHoldsIsLeftToIt) {
  // Task rows x and y of the tip, x held over [1, 2) s: meanwhile the law is the one controlling
  // y alone under the constraint, and Ok (the held row is no singular direction); before, the
  // law controlling x and y without it. Tolerance: the held row is a zero row of Λ_c instead of
  // an absent one, round-off of the same factorisation.
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q = Vector3(0.4, 1.1, 0.9), v = Vector3(0.2, -0.3, 0.1);
  TaskReference ref = lower(model, q);
  ref.p.x() += 0.2;
  const ControllerConfig yOnly = planarConfig(model, q, false);
  ControllerConfig xy = yOnly, xyFree = yOnly;
  xy.constrained.taskAxes = {true, true, false, false, false, false};
  xy.constrained.constraints[0].from = 1.0;
  xy.constrained.constraints[0].until = 2.0;
  xyFree.constrained.taskAxes = xy.constrained.taskAxes;
  xyFree.constrained.constraints.clear();
  for (const std::string name : {"fa", "far", "uacf"}) {
    SCOPED_TRACE(name);
    const auto law = makeController(name, model, xy);
    const auto held = makeController(name, model, yOnly);
    const auto free = makeController(name, model, xyFree);
    law->reset(q, v);
    held->reset(q, v);
    free->reset(q, v);
    ControlStatus status, other;
    const VectorX during = torqueAt(*law, 1.5, q, v, ref, status);
    EXPECT_EQ(status, ControlStatus::Ok);
    const VectorX tauHeld = torqueAt(*held, 1.5, q, v, ref, other);
    EXPECT_LT((during - tauHeld).norm(), 1e-9 * (1.0 + tauHeld.norm()));
    const VectorX after = torqueAt(*law, 2.5, q, v, ref, status);
    EXPECT_LT((after - torqueAt(*free, 2.5, q, v, ref, other)).norm(), 1e-12);
  }
}

TEST(MistryControllers, ContactMadeAndReleasedInClosedLoop) {
  // The plant and the law hold the tip's x over [0.3, 0.8) s, where the tip is at 0.3 s: λ = 0
  // outside, x held within 1 µm inside, the passive joint without torque under UAN; FA on tip x
  // and y reaches a target 15 cm off the line given at the release.
  const Model model = test::loadRobot("planar3.urdf");
  const VectorX q0 = Vector3(0.4, 1.1, 0.9);
  const int tip = model.frameIndex("tip");
  for (const std::string name : {"fa", "uan"}) {
    SCOPED_TRACE(name);
    ControllerConfig config = planarConfig(model, q0, name == "uan");
    if (name == "fa") config.constrained.taskAxes = {true, true, false, false, false, false};
    PointConstraint& c = config.constrained.constraints[0];
    c.from = 0.3;
    c.until = 0.8;
    c.anchorOnActivation = true;
    PlantOptions options;
    options.constraints = config.constrained.constraints;
    options.passiveJoints = config.constrained.passiveJoints;
    Plant plant(model, options);
    plant.reset(q0, VectorX::Zero(3));
    const auto law = makeController(name, model, config);
    law->reset(q0, VectorX::Zero(3));
    TaskReference ref = lower(model, q0);
    ref.p.y() += 0.6;  // 0.4 m lower
    Data data(model);
    VectorX tau(3);
    double anchor = 0.0, heldMax = 0.0, lambdaMax = 0.0, passiveMax = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double t = plant.time();
      if (k == 800) ref.p.x() -= 0.15;  // once released, off the line
      law->activateConstraints(t);
      law->updateCoefficients(plant.q(), plant.v());
      ASSERT_NE(law->computeTorque(plant.q(), plant.v(), ref, VectorX(), tau),
                ControlStatus::NonFinite)
          << "t = " << t;
      passiveMax = std::max(passiveMax, std::abs(tau[2]));
      ASSERT_EQ(plant.step(tau), StepStatus::Ok) << "t = " << t;
      forwardKinematics(model, data, plant.q());
      const double x = framePlacement(model, data, tip).p.x();
      const double midpoint = t + 0.5 * options.dt;
      if (midpoint >= 0.3 && midpoint < 0.8) {
        heldMax = std::max(heldMax, std::abs(x - anchor));
        lambdaMax = std::max(lambdaMax, plant.constraintForces().norm());
      } else {
        EXPECT_EQ(plant.constraintForces().norm(), 0.0) << "t = " << t;  // exactly: no rows
        if (midpoint < 0.3) anchor = x;
      }
    }
    EXPECT_LT(heldMax, 1e-6);
    EXPECT_GT(lambdaMax, 1e-3);
    forwardKinematics(model, data, plant.q());
    const Vector3 p = framePlacement(model, data, tip).p;
    EXPECT_NEAR(p.y(), ref.p.y(), 0.01);
    if (name == "fa") {
      EXPECT_GT(std::abs(p.x() - anchor), 0.1);  // released, then moved off the line
      EXPECT_NEAR(p.x(), ref.p.x(), 0.01);
    } else {
      EXPECT_LE(passiveMax, 1e-9);
    }
  }
}

}  // namespace
}  // namespace cosmos
