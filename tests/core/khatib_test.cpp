// The Khatib 1987 controller in closed loop with a perfect model: decoupling, null-space
// consistency, the force/motion selection, the velocity-limited attractor and singular poses.
#include <gtest/gtest.h>

#include <random>

#include "core/aba.hpp"
#include "core/controller_joint.hpp"
#include "core/controller_khatib.hpp"
#include "core/crba.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/operational_space.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

ControllerConfig pandaConfig(const Model& model, TaskType type = TaskType::Pose) {
  ControllerConfig c;
  c.frame = model.frameIndex("panda_link8");
  c.task = type;
  return c;
}

TaskReference randomReference(std::mt19937& rng) {
  TaskReference r;
  r.p = Vector3(0.4, 0.1, 0.5) + test::randomVector(3, rng, 0.05);
  r.pd = test::randomVector(3, rng, 0.2);
  r.pdd = test::randomVector(3, rng, 1.0);
  r.orientation = Eigen::Quaterniond(Eigen::Vector4d(test::randomVector(4, rng))).normalized();
  r.w = test::randomVector(3, rng, 0.5);
  r.wd = test::randomVector(3, rng, 1.0);
  return r;
}

// Task acceleration J q̈ + J̇ q̇ that the plant (same model) produces under τ.
VectorX taskAcceleration(const Model& model, const Controller& c, const VectorX& q,
                         const VectorX& v, const VectorX& tau) {
  Data plant(model);
  const VectorX qdd = aba(model, plant, q, v, tau);
  return c.operationalSpace().J * qdd + VectorX(c.operationalSpace().h);
}

TEST(Khatib, TrackingGivesTheReferenceAccelerationWhateverTheNullSpaceTerm) {
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(1);
  for (int t = 0; t < 20; ++t) {
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng, 0.5);
    const TaskReference ref = randomReference(rng);
    KhatibOptions stiff;
    stiff.xi = 30.0;
    KhatibOptions none;
    none.xi = 0.0;
    ControllerConfig cfg = pandaConfig(model);
    cfg.alpha = 5.0;
    cfg.qRest = test::randomConfiguration(model, rng);
    KhatibController a(model, cfg, stiff), b(model, cfg, none);
    VectorX tauA(model.nv), tauB(model.nv);
    for (KhatibController* c : {&a, &b}) c->updateCoefficients(q, v);
    if (a.operationalSpace().singularDirections > 0) continue;
    a.computeTorque(q, v, ref, VectorX(), tauA);
    b.computeTorque(q, v, ref, VectorX(), tauB);
    TaskVector xr;
    referenceAcceleration(ref, a.taskState(), cfg.gains, TaskType::Pose, xr);
    const double scale = std::max(1.0, xr.norm());
    // Decoupling is exact up to the conditioning of Λ: 1e-7 relative.
    EXPECT_LT((taskAcceleration(model, a, q, v, tauA) - VectorX(xr)).norm(), 1e-7 * scale);
    EXPECT_LT((taskAcceleration(model, b, q, v, tauB) - VectorX(xr)).norm(), 1e-7 * scale);
    EXPECT_GT((tauA - tauB).norm(), 1e-3);  // the null-space term did act on the joints
  }
}

TEST(Khatib, ForceRowsReceiveTheirForceAndMotionRowsTheirAcceleration) {
  // Ω = diag(1 1 0 1 1 1): z is force controlled with F_d = 10 N; task acceleration is then
  // Ω F*_m + Ω̄ Λ⁻¹ F_a with F_a = Ω̄ F_d − Λ Ω̄ k_vf ẋ (khatib (17-19)): the motion rows get their
  // acceleration exactly, the force row −k_vf ẋ_z + (Λ⁻¹)_zz F_d.
  const Model model = test::loadRobot("panda.urdf");
  std::mt19937 rng(2);
  KhatibOptions o;
  o.selection = TaskVector::Ones(6);
  o.selection[2] = 0.0;
  o.forceTarget = TaskVector::Zero(6);
  o.forceTarget[2] = 10.0;
  const ControllerConfig cfg = pandaConfig(model);
  KhatibController c(model, cfg, o);
  const VectorX q = (VectorX(7) << 0.1, -0.4, 0.2, -2.0, 0.1, 1.6, 0.7).finished();
  const VectorX v = test::randomVector(7, rng, 0.3);
  const TaskReference ref = randomReference(rng);
  c.updateCoefficients(q, v);
  VectorX tau(7);
  ASSERT_EQ(c.computeTorque(q, v, ref, VectorX(), tau), ControlStatus::Ok);
  TaskVector xr;
  referenceAcceleration(ref, c.taskState(), cfg.gains, TaskType::Pose, xr);
  Vector6 xdot;
  xdot << c.taskState().pd, c.taskState().w;
  VectorX expected = xr;
  expected[2] = -o.forceDamping * xdot[2] + c.operationalSpace().LambdaInv(2, 2) * 10.0;
  EXPECT_LT((taskAcceleration(model, c, q, v, tau) - expected).norm(), 1e-7);
}

// Semi-implicit Euler closed loop at 1 kHz with a perfect model.
struct Loop {
  const Model& model;
  Data plant;
  VectorX q, v, tau;
  Loop(const Model& m, const VectorX& q0)
      : model(m), plant(m), q(q0), v(VectorX::Zero(m.nv)), tau(VectorX::Zero(m.nv)) {}
  void step(Controller& c, const TaskReference& ref, double dt) {
    c.updateCoefficients(q, v);
    c.computeTorque(q, v, ref, VectorX(), tau);
    v += dt * aba(model, plant, q, v, tau);
    integrate(model, q, dt * v, q);
  }
};

TEST(Khatib, AttractorMovesInAStraightLineAtVmaxAndStopsWithoutOvershoot) {
  const Model model = test::loadRobot("panda.urdf");
  KhatibOptions o;
  o.attractor = true;
  o.vMax = 0.25;
  KhatibController c(model, pandaConfig(model), o);
  const VectorX q0 = (VectorX(7) << 0.0, -0.5, 0.0, -2.2, 0.0, 1.7, 0.785).finished();
  Loop loop(model, q0);
  c.reset(q0, loop.v);
  Data d(model);
  forwardKinematics(model, d, q0);
  const SE3 start = framePlacement(model, d, c.config().frame);
  TaskReference goal;
  goal.p = start.p + Vector3(0.0, 0.35, -0.1);
  goal.orientation = Eigen::Quaterniond(start.R);
  const Vector3 dir = (goal.p - start.p).normalized();
  const double length = (goal.p - start.p).norm();
  double maxSpeed = 0, maxDeviation = 0, maxProgress = 0;
  int cruising = 0, cruisingAtVmax = 0;
  for (int k = 0; k < 4000; ++k) {
    loop.step(c, goal, 1e-3);
    const TaskState& x = c.taskState();
    const Vector3 r = x.p - start.p;
    const double progress = r.dot(dir);
    maxProgress = std::max(maxProgress, progress);
    maxDeviation = std::max(maxDeviation, (r - progress * dir).norm());
    maxSpeed = std::max(maxSpeed, x.pd.norm());
    if (progress > 0.2 * length && progress < 0.6 * length) {
      ++cruising;
      cruisingAtVmax += std::abs(x.pd.norm() - o.vMax) < 0.02 * o.vMax ? 1 : 0;
    }
  }
  EXPECT_GT(cruising, 100);
  EXPECT_EQ(cruisingAtVmax, cruising);    // within 2 % of V_max while cruising
  EXPECT_LT(maxSpeed, 1.02 * o.vMax);     // never faster than V_max (2 % for the transient)
  EXPECT_LT(maxDeviation, 1e-3);          // a straight line to within 1 mm
  EXPECT_LT(maxProgress - length, 1e-3);  // overshoot below 1 mm (critically damped gains)
  EXPECT_LT((c.taskState().p - goal.p).norm(), 1e-4);
}

TEST(Khatib, NullSpaceGravityHoldsThePostureOfARedundantArm) {
  // The Panda holds its hand position (a position task, 4 redundant joints) at a posture away
  // from the rest of its joints' gravity: with g in Γ₀ the self-motion stays at the posture; with
  // the task part p = J̄ᵀ g alone it sags under gravity against the posture stiffness.
  const Model model = test::loadRobot("panda.urdf");
  const VectorX q0 = (VectorX(7) << 0.3, -0.2, 0.4, -2.0, 0.6, 1.8, 0.5).finished();
  ControllerConfig cfg = pandaConfig(model, TaskType::Position);
  cfg.qRest = q0;
  cfg.Kw = VectorX::Constant(7, 5.0);  // a soft posture [N·m/rad]
  Data d(model);
  forwardKinematics(model, d, q0);
  TaskReference hold;
  hold.p = framePlacement(model, d, cfg.frame).p;
  double drift[2];
  for (const bool withGravity : {true, false}) {
    KhatibOptions o;
    o.nullSpaceGravity = withGravity;  // default off: khatib (34-38)
    KhatibController c(model, cfg, o);
    Loop loop(model, q0);
    for (int k = 0; k < 2000; ++k) loop.step(c, hold, 1e-3);
    drift[withGravity ? 0 : 1] = (loop.q - q0).cwiseAbs().maxCoeff();
  }
  EXPECT_LT(drift[0], 1e-3);
  EXPECT_GT(drift[1], 0.05);
}

TEST(Khatib, SingularPoseGivesFiniteTorques) {
  const Model model = test::loadRobot("puma560.urdf");
  ControllerConfig cfg;
  cfg.frame = model.frameIndex("flange");
  KhatibController c(model, cfg);
  const VectorX q = (VectorX(6) << 0.1, 0.7, 2.5, 0.4, 0.0, -0.2).finished();  // q5 = 0: wrist
  const VectorX v = VectorX::Constant(6, 0.2);
  c.reset(q, v);
  TaskReference ref;
  ref.p = Vector3(0.5, 0.0, 0.6);
  VectorX tau(6);
  EXPECT_EQ(c.computeTorque(q, v, ref, VectorX(), tau), ControlStatus::Singular);
  EXPECT_TRUE(tau.allFinite());
  EXPECT_LT(tau.norm(), 1e4);
}

TEST(Khatib, ServoMuFromVelocityProductsIsTheExactMuAtTheMeasuredVelocity) {
  // khatib (22-24): the coefficient level at (q_c, q̇_c) evaluates B̃, C̃; the servo at a new q̇
  // gives μ(q_c, q̇), C(q_c, q̇) q̇ + g and J̇ q̇ as if the coefficients were evaluated there.
  for (const char* robot : {"panda.urdf", "puma560.urdf", "space_robot.urdf"}) {
    const Model model = test::loadRobot(robot);
    ControllerConfig config;
    config.frame = static_cast<int>(model.frames.size()) - 1;
    config.task = TaskType::Pose;
    config.velocityProducts = true;
    KhatibController controller(model, config);
    Data reference(model);
    OperationalSpace os(model, config.frame, TaskType::Pose);
    std::mt19937 rng(11);
    VectorX tau(model.nv);
    for (int t = 0; t < 10; ++t) {
      const VectorX q = test::randomConfiguration(model, rng);
      controller.reset(q, test::randomVector(model.nv, rng));
      const VectorX v = test::randomVector(model.nv, rng, 2.0);
      controller.computeTorque(q, v, TaskReference{}, VectorX(), tau);
      computeDynamicCoefficients(model, reference, q, v);
      computeOperationalSpace(model, reference, os);
      const auto& servo = controller.operationalSpace();
      const double scale = 1.0 + VectorX(os.mu).norm();
      EXPECT_LT((VectorX(servo.mu) - VectorX(os.mu)).norm(), 1e-12 * scale) << robot;
      EXPECT_LT((VectorX(servo.h) - VectorX(os.h)).norm(), 1e-12 * (1.0 + VectorX(os.h).norm()))
          << robot;
      EXPECT_LT((controller.data().nle - reference.nle).norm(), 1e-12 * reference.nle.norm())
          << robot;
    }
  }
}

TEST(JointSpaceBaselines, ComputedTorqueAndPdGravityConverge) {
  const Model model = test::loadRobot("panda.urdf");
  const VectorX q0 = (VectorX(7) << 0.0, -0.5, 0.0, -2.2, 0.0, 1.7, 0.785).finished();
  const VectorX target = q0 + VectorX::Constant(7, 0.1);
  // Computed torque: unit-mass error dynamics ë + 20 ė + 100 e = 0. PD: the same per joint on the
  // diagonal of M (the Panda's wrist inertia is 100× its shoulder's; uniform gains would be stiff
  // beyond what a 1 ms step integrates).
  ControllerConfig cfg = pandaConfig(model);
  cfg.Kqp = VectorX::Constant(7, 100.0);
  cfg.Kqd = VectorX::Constant(7, 20.0);
  ComputedTorqueController ct(model, cfg);
  Data d(model);
  const VectorX Mdiag = crba(model, d, q0).diagonal();
  cfg.Kqp = 100.0 * Mdiag;
  cfg.Kqd = 20.0 * Mdiag;
  PdGravityController pd(model, cfg);
  for (JointSpaceController* c : std::initializer_list<JointSpaceController*>{&ct, &pd}) {
    Loop loop(model, q0);
    c->reset(q0, loop.v);
    c->setJointReference(target, VectorX::Zero(7), VectorX::Zero(7));
    for (int k = 0; k < 3000; ++k) loop.step(*c, TaskReference{}, 1e-3);
    // Computed torque: e^{-10·3} of 0.26 rad. PD: the off-diagonal coupling of M slows some modes;
    // 1e-3 rad after 3 s.
    EXPECT_LT((loop.q - target).norm(), c->name() == "computed_torque" ? 1e-6 : 1e-3) << c->name();
  }
}

}  // namespace
}  // namespace cosmos
