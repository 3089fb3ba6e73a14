// The constrained and underactuated laws of Mistry & Righetti (core/mistry_controllers.hpp),
// checked against the constrained plant dynamics (core/constraint.hpp) rather than against
// themselves: every law gives the task the reference acceleration; FAR and UACF move the joints as
// FA does; the passive joint's torque is zero; FAR's torque is never larger than FA's; without
// constraints and passive joints FA is the Gauss law; the projector identities (6, 9, 37); the
// Fig. 8 posture is Singular for UACF only; the two-task forms (21-22) keep the primary task.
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

}  // namespace
}  // namespace cosmos
