// The eight controllers of nakanishi §3 in closed loop with a perfect model (controller model =
// plant model, no noise): the ideal task error dynamics ë + K_d ė + K_p e = 0 the paper derives
// (30, 41, 57, 61, 67) as the identity J q̈ + J̇ q̇ = ẍ_r through forward dynamics, the leak of the
// torque-level null space into the task (48), null-space terms that produce no task acceleration,
// Hsu's φ_N against its definition (28), the velocity laws against their equations (11-14, 23),
// and a short simulation in which every law reaches a fixed pose target on the Panda.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/aba.hpp"
#include "core/crba.hpp"
#include "core/jacobian.hpp"
#include "core/kinematics.hpp"
#include "core/nakanishi_controllers.hpp"
#include "core/rnea.hpp"
#include "test_models.hpp"

namespace cosmos {
namespace {

using Factory = std::function<std::unique_ptr<Controller>(const Model&, const ControllerConfig&)>;

template <typename C>
Factory factory() {
  return [](const Model& model, const ControllerConfig& config) {
    return std::make_unique<C>(model, config);
  };
}

enum class Level { Velocity, Acceleration, Force };

struct Law {
  std::string name;
  Factory make;
  Level level;
  bool nullInAcceleration;  // K_q,d and α act on accelerations (premultiplied by M)
};

// The eight laws in the paper's order (§3, 1-8).
const std::vector<Law>& laws() {
  static const std::vector<Law> all = {
      {"vel_integration", factory<VelIntegration>(), Level::Velocity, false},
      {"vel_no_integration", factory<VelNoIntegration>(), Level::Velocity, false},
      {"acc_hsu", factory<AccHsu>(), Level::Acceleration, true},
      {"acc_simplified_m", factory<AccSimplifiedM>(), Level::Acceleration, true},
      {"acc_simplified", factory<AccSimplified>(), Level::Acceleration, false},
      {"gauss", factory<Gauss>(), Level::Force, false},
      {"dyn_decoupling", factory<DynDecoupling>(), Level::Force, false},
      {"dyn_decoupling_m", factory<DynDecouplingM>(), Level::Force, true},
  };
  return all;
}

const Law& law(const std::string& name) {
  for (const Law& l : laws()) {
    if (l.name == name) return l;
  }
  throw std::invalid_argument("no law " + name);
}

// The gains of nakanishi §6.1, high task-space gain setting:
//  - velocity laws 1-2: K_p = 10 I [1/s], K_o = 50 I [1/s];
//  - acceleration and force laws 3-8: K_p = 50 I [1/s²], K_d = √50 I [1/s], K_o = 1000 I [1/s²],
//    K_a = √1000 I [1/s]; law 3 K_o = 400 I, K_a = √400 I (footnote 4: 1000 was unstable there);
//  - null space premultiplied by M (laws 3 with K_N = K_q,d, 4, 8): "a uniform value of 50" for
//    K_q,d [1/s], with α K_w = 1 [1/s²];
//  - the joint PD gains of the velocity laws, also the torque-level null-space gains of laws 5-7,
//    are given only as "≈ 200 ms rise time for a 0.03 rad step": for the Panda we take K_q,d =
//    5 N·m·s/rad, K_q,p = α K_w = 50 N·m/rad (laws 1-2: α K_w = 1 [1/s], a velocity gain).
// The rest posture is the start posture (reset).
ControllerConfig paperConfig(const Law& law, int frame, TaskType task, int nv) {
  ControllerConfig c;
  c.frame = frame;
  c.task = task;
  c.servoGainBound = false;  // the laws as the paper writes them
  if (law.level == Level::Velocity) {
    c.gains.Kp = Vector3::Constant(10.0);
    c.gains.Ko = Vector3::Constant(50.0);
  } else {
    c.gains.Kp = Vector3::Constant(50.0);
    c.gains.Kd = Vector3::Constant(std::sqrt(50.0));
    const double Ko = law.name == "acc_hsu" ? 400.0 : 1000.0;
    c.gains.Ko = Vector3::Constant(Ko);
    c.gains.Ka = Vector3::Constant(std::sqrt(Ko));
  }
  c.Kw = VectorX::Ones(nv);
  if (law.nullInAcceleration) {
    c.Kqd = VectorX::Constant(nv, 50.0);
    c.alpha = 1.0;
  } else {
    c.Kqd = VectorX::Constant(nv, 5.0);
    c.Kqp = VectorX::Constant(nv, 50.0);
    c.alpha = law.level == Level::Velocity ? 1.0 : 50.0;
  }
  c.servoPeriod = 1e-3;
  return c;
}

Eigen::Quaterniond randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

// A random reference near the measured point: p within 0.2 m, random orientation, velocities and
// accelerations.
TaskReference randomReference(const TaskState& x, std::mt19937& rng) {
  TaskReference r;
  r.p = x.p + Vector3(test::randomVector(3, rng, 0.2));
  r.pd = test::randomVector(3, rng, 0.5);
  r.pdd = test::randomVector(3, rng, 2.0);
  r.orientation = randomQuaternion(rng);
  r.w = test::randomVector(3, rng, 1.0);
  r.wd = test::randomVector(3, rng, 3.0);
  return r;
}

// The task rows of a 6-vector [linear; angular].
TaskVector taskRows(const Motion& m, TaskType type) {
  if (type == TaskType::Position) return m.head<3>();
  if (type == TaskType::Orientation) return m.tail<3>();
  return m;
}

// The plant: q̈ = ABA(q, q̇, τ), then the task acceleration J q̈ + J̇ q̇.
TaskVector taskAcceleration(const Model& model, Data& plant, int frame, TaskType type,
                            const VectorX& q, const VectorX& v, const VectorX& tau) {
  const VectorX qdd = aba(model, plant, q, v, tau);
  forwardKinematics(model, plant, q, v, qdd);
  return taskRows(frameClassicalAcceleration(model, plant, frame), type);
}

// ẍ_r of nakanishi (77-79) from the plant's own measurement of the operational point.
TaskVector referenceFromPlant(const Model& model, Data& plant, int frame, TaskType type,
                              const VectorX& q, const VectorX& v, const TaskReference& ref,
                              const TaskGains& gains) {
  forwardKinematics(model, plant, q, v);
  TaskVector xdd;
  referenceAcceleration(ref, measureTask(model, plant, frame), gains, type, xdd);
  return xdd;
}

// The task Jacobian at q from scratch.
MatrixX taskJacobian(const Model& model, const VectorX& q, int frame, TaskType type) {
  Data data(model);
  Matrix6X J6(6, model.nv);
  computeFrameJacobian(model, data, q, frame, J6);
  if (type == TaskType::Position) return J6.topRows(3);
  if (type == TaskType::Orientation) return J6.bottomRows(3);
  return J6;
}

MatrixX pseudoInverse(const MatrixX& J) { return J.transpose() * (J * J.transpose()).inverse(); }

const char* typeName(TaskType t) {
  return t == TaskType::Position ? "Position" : t == TaskType::Pose ? "Pose" : "Orientation";
}

// The random-state property cases: the Panda's flange, position-only and full pose.
class NakanishiProperties : public ::testing::TestWithParam<TaskType> {
 protected:
  void SetUp() override {
    model = test::loadRobot("panda.urdf");
    frame = model.frameIndex("panda_link8");
    ASSERT_GE(frame, 0);
  }

  // Gains of §6 for `l` with a random rest posture and random positive K_q,d (so ∇g and the
  // damping are generic), or with the null-space terms off.
  ControllerConfig config(const Law& l, bool nullSpaceTerms) {
    ControllerConfig c = paperConfig(l, frame, GetParam(), model.nv);
    c.qRest = test::randomConfiguration(model, rng);
    c.Kw = VectorX::Constant(model.nv, 1.0) + test::randomVector(model.nv, rng, 0.5);
    c.Kqd = c.Kqd.cwiseProduct(VectorX::Constant(model.nv, 1.0) +
                               test::randomVector(model.nv, rng, 0.5));
    if (!nullSpaceTerms) {
      c.alpha = 0.0;
      c.Kqd.setZero();
    }
    return c;
  }

  // One servo tick at (q, v) after a reset one servo period earlier at (q − q̇ Δt, q̇), so that the
  // numerical derivatives (J̇† of law 3) are those of a real trajectory.
  ControlStatus tick(Controller& c, const VectorX& q, const VectorX& v, const TaskReference& ref,
                     VectorX& tau) {
    c.reset(q - c.config().servoPeriod * v, v);
    c.updateCoefficients(q, v);
    return c.computeTorque(q, v, ref, VectorX(), tau);
  }

  Model model;
  int frame = -1;
  std::mt19937 rng{11};
};

TEST_P(NakanishiProperties, IdealTaskErrorDynamics) {
  // Laws 3, 4, 6, 7, 8 with their null-space terms on: J q̈ + J̇ q̇ = ẍ_r, i.e. ë + K_d ė + K_p e = 0
  // (30, 41, 57, 61, 67). Law 5 only without its null-space torque (α = 0, K_q,d = 0, so ξ₂ = 0):
  // with it, (48) drives the error (next test).
  Data plant(model);
  for (const std::string name : {"acc_hsu", "acc_simplified_m", "acc_simplified", "gauss",
                                 "dyn_decoupling", "dyn_decoupling_m"}) {
    const Law& l = law(name);
    int checked = 0;
    for (int t = 0; t < 30; ++t) {
      auto c = l.make(model, config(l, name != "acc_simplified"));
      const VectorX q = test::randomConfiguration(model, rng);
      const VectorX v = test::randomVector(model.nv, rng);
      forwardKinematics(model, plant, q, v);
      const TaskReference ref = randomReference(measureTask(model, plant, frame), rng);
      VectorX tau(model.nv);
      if (tick(*c, q, v, ref, tau) != ControlStatus::Ok) continue;  // near a singularity
      ++checked;
      const TaskVector xdd = taskAcceleration(model, plant, frame, GetParam(), q, v, tau);
      const TaskVector xddRef =
          referenceFromPlant(model, plant, frame, GetParam(), q, v, ref, c->config().gains);
      // Exact identities of the algebra: rounding in M⁻¹ (ABA) and (J Jᵀ)⁻¹ or Λ, relative to the
      // size of ẍ_r (K_o = 1000 makes it ~10³).
      EXPECT_LT((xdd - xddRef).norm(), 1e-8 * std::max(1.0, xddRef.norm()))
          << name << " case " << t;
    }
    EXPECT_GT(checked, 20) << name;
  }
}

TEST_P(NakanishiProperties, AccSimplifiedNullSpaceTorqueDrivesTheTaskAsEq48) {
  // Law 5: M q̈ = M J† (ẍ_r − J̇ q̇) + (I − J† J) ξ₂ (47), hence
  // J q̈ + J̇ q̇ − ẍ_r = J M⁻¹ (I − J† J) ξ₂ (48), nonzero in general: M⁻¹ does not preserve the
  // kernel of J. (The paper's (48) writes this with −ξ₂ = K_q,d q̇ + α K_w (q_rest − q): the sign of
  // the α term there disagrees with ξ₂ = −K_q,d q̇ − α ∇g of (46); the identity below uses (46).)
  Data plant(model), dyn(model);
  const Law& l = law("acc_simplified");
  int checked = 0;
  for (int t = 0; t < 30; ++t) {
    const ControllerConfig cfg = config(l, true);
    auto c = l.make(model, cfg);
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    forwardKinematics(model, plant, q, v);
    const TaskReference ref = randomReference(measureTask(model, plant, frame), rng);
    VectorX tau(model.nv);
    if (tick(*c, q, v, ref, tau) != ControlStatus::Ok) continue;
    ++checked;
    const TaskVector xdd = taskAcceleration(model, plant, frame, GetParam(), q, v, tau);
    const TaskVector xddRef =
        referenceFromPlant(model, plant, frame, GetParam(), q, v, ref, cfg.gains);
    const MatrixX J = taskJacobian(model, q, frame, GetParam());
    const MatrixX Jp = pseudoInverse(J);
    const MatrixX Minv = MatrixX(crba(model, dyn, q)).inverse();
    const VectorX xi2 = -cfg.Kqd.cwiseProduct(v) - cfg.alpha * cfg.Kw.cwiseProduct(q - cfg.qRest);
    const VectorX rhs = J * Minv * (MatrixX::Identity(model.nv, model.nv) - Jp * J) * xi2;  // (48)
    // Rounding as above; the leak itself is ~1-100 m/s², so the comparison is not vacuous.
    EXPECT_GT(rhs.norm(), 1e-2) << "case " << t;
    EXPECT_LT((xdd - xddRef - rhs).norm(), 1e-8 * std::max(1.0, xddRef.norm())) << "case " << t;
  }
  EXPECT_GT(checked, 20);
}

TEST_P(NakanishiProperties, NullSpaceTermsProduceNoTaskAcceleration) {
  // The dynamically consistent laws 6, 7, 8 (Nᵀ τ_null: J M⁻¹ Nᵀ = 0), and the acceleration laws
  // 3, 4 with a perfect model (J (I − J† J) = 0): the same state and reference with α, K_q,d on or
  // off give the same task acceleration, though very different torques.
  Data plant(model);
  for (const std::string name :
       {"acc_hsu", "acc_simplified_m", "gauss", "dyn_decoupling", "dyn_decoupling_m"}) {
    const Law& l = law(name);
    int checked = 0;
    for (int t = 0; t < 30; ++t) {
      auto with = l.make(model, config(l, true));
      auto without = l.make(model, config(l, false));
      const VectorX q = test::randomConfiguration(model, rng);
      const VectorX v = test::randomVector(model.nv, rng);
      forwardKinematics(model, plant, q, v);
      const TaskReference ref = randomReference(measureTask(model, plant, frame), rng);
      VectorX tauWith(model.nv), tauWithout(model.nv);
      if (tick(*with, q, v, ref, tauWith) != ControlStatus::Ok) continue;
      ASSERT_EQ(tick(*without, q, v, ref, tauWithout), ControlStatus::Ok);
      ++checked;
      // The null-space torques differ (for a 6-D task on 7 joints the null space is one
      // direction, so they can be small): far above what the 1e-8 comparison below can hide.
      EXPECT_GT((tauWith - tauWithout).norm(), 1e-4) << name << " case " << t;
      const TaskVector a = taskAcceleration(model, plant, frame, GetParam(), q, v, tauWith);
      const TaskVector b = taskAcceleration(model, plant, frame, GetParam(), q, v, tauWithout);
      // Rounding in ABA and the projectors, relative to the task acceleration.
      EXPECT_LT((a - b).norm(), 1e-8 * std::max(1.0, b.norm())) << name << " case " << t;
    }
    EXPECT_GT(checked, 20) << name;
  }
}

TEST_P(NakanishiProperties, HsuNullSpaceTermIsEq28) {
  // φ_N of Hsu et al. as the paper first writes it (28-29),
  //   φ_N = (I − J† J)(ḣ + K_N e_N) − (J† J̇ J† + J̇†) J (h − q̇),  e_N = (I − J† J)(h − q̇),
  // with h = −α ∇g and J̇, J̇† by central differences along q̇, against the controller's (31)
  // form, recovered from its torque: φ_N = M⁻¹ (τ − C − g) − J† (ẍ_r − J̇ q̇).
  const Law& l = law("acc_hsu");
  Data plant(model), dyn(model);
  int checked = 0;
  for (int t = 0; t < 20; ++t) {
    ControllerConfig cfg = config(l, true);
    cfg.servoPeriod = 1e-6;  // the controller's backward difference of J†, O(Δt) accurate
    auto c = l.make(model, cfg);
    const VectorX q = test::randomConfiguration(model, rng);
    const VectorX v = test::randomVector(model.nv, rng);
    forwardKinematics(model, plant, q, v);
    const TaskReference ref = randomReference(measureTask(model, plant, frame), rng);
    VectorX tau(model.nv);
    if (tick(*c, q, v, ref, tau) != ControlStatus::Ok) continue;
    ++checked;
    const int n = model.nv;
    const MatrixX I = MatrixX::Identity(n, n);
    const double eps = 1e-6;
    const MatrixX J = taskJacobian(model, q, frame, GetParam());
    const MatrixX Jp = pseudoInverse(J);
    const MatrixX Jplus = taskJacobian(model, q + eps * v, frame, GetParam());
    const MatrixX Jminus = taskJacobian(model, q - eps * v, frame, GetParam());
    const MatrixX Jdot = (Jplus - Jminus) / (2 * eps);
    const MatrixX Jpdot = (pseudoInverse(Jplus) - pseudoInverse(Jminus)) / (2 * eps);
    const VectorX h = -cfg.alpha * cfg.Kw.cwiseProduct(q - cfg.qRest);
    const VectorX hdot = -cfg.alpha * cfg.Kw.cwiseProduct(v);
    const VectorX eN = (I - Jp * J) * (h - v);  // (29)
    const VectorX phi28 = (I - Jp * J) * (hdot + cfg.Kqd.cwiseProduct(eN)) -
                          (Jp * Jdot * Jp + Jpdot) * J * (h - v);  // (28)
    const MatrixX M = crba(model, dyn, q);
    const VectorX nle = nonLinearEffects(model, dyn, q, v);
    const TaskVector xddRef =
        referenceFromPlant(model, plant, frame, GetParam(), q, v, ref, cfg.gains);
    const VectorX phi = M.ldlt().solve(tau - nle) - Jp * (xddRef - c->operationalSpace().h);
    // The controller's J̇† is a backward difference over Δt = 1e-6 s: truncation ~1e-6 relative,
    // rounding ~1e-16 cond(J Jᵀ) / Δt ≲ 1e-5 (observed ≤ 1e-5). The two forms agree only up to
    // J̇ J† + J J̇† = 0 of the exact derivatives, which (31) uses.
    EXPECT_LT((phi - phi28).norm(), 1e-4 * std::max(1.0, phi28.norm())) << "case " << t;
  }
  EXPECT_GT(checked, 10);
}

TEST_P(NakanishiProperties, VelocityLawsFollowTheirEquations) {
  // Two servo ticks of laws 1 and 2 against (11)-(14) and (23) written with explicit matrices:
  // q̇_r = J† ẋ_r − α (I − J† J) ∇g, q̈_r = (q̇_r − q̇(t₀)) / Δt, q_r = q(t₀) + q̇_r Δt, and
  // τ₁ = M(q_r) q̈_r + C(q_r, q̇_r) + g(q_r) + K_q,d (q̇_r − q̇) + K_q,p (q_r − q),
  // τ₂ = M(q) q̈_r + C(q, q̇) + g(q) + K_q,d (q̇_r − q̇).
  Data plant(model), dyn(model);
  for (const std::string name : {"vel_integration", "vel_no_integration"}) {
    const Law& l = law(name);
    for (int t = 0; t < 10; ++t) {
      const ControllerConfig cfg = config(l, true);
      auto c = l.make(model, cfg);
      const double dt = cfg.servoPeriod;
      const VectorX q0 = test::randomConfiguration(model, rng);
      const VectorX v0 = test::randomVector(model.nv, rng);
      const VectorX v = v0 + test::randomVector(model.nv, rng, 0.01);
      const VectorX q = q0 + dt * v;
      forwardKinematics(model, plant, q, v);
      const TaskState x = measureTask(model, plant, frame);
      const TaskReference ref = randomReference(x, rng);
      c->reset(q0, v0);
      c->updateCoefficients(q, v);
      VectorX tau(model.nv);
      if (c->computeTorque(q, v, ref, VectorX(), tau) != ControlStatus::Ok) continue;
      TaskVector xdr;
      referenceVelocity(ref, x, cfg.gains, GetParam(), xdr);
      const MatrixX J = taskJacobian(model, q, frame, GetParam());
      const MatrixX Jp = pseudoInverse(J);
      const VectorX grad = cfg.Kw.cwiseProduct(q - cfg.qRest);
      const VectorX qdr =
          Jp * xdr - cfg.alpha * (MatrixX::Identity(model.nv, model.nv) - Jp * J) * grad;
      const VectorX qddr = (qdr - v0) / dt;
      VectorX expected;
      if (name == "vel_integration") {
        const VectorX qr = q0 + qdr * dt;
        expected = MatrixX(crba(model, dyn, qr)) * qddr + nonLinearEffects(model, dyn, qr, qdr) +
                   cfg.Kqd.cwiseProduct(qdr - v) + cfg.Kqp.cwiseProduct(qr - q);
        const auto* c1 = dynamic_cast<const VelIntegration*>(c.get());
        ASSERT_NE(c1, nullptr);
        EXPECT_LT((c1->referencePosition() - qr).norm(), 1e-12);  // a sum of O(1) numbers
      } else {
        expected = MatrixX(crba(model, dyn, q)) * qddr + nonLinearEffects(model, dyn, q, v) +
                   cfg.Kqd.cwiseProduct(qdr - v);
      }
      // q̈_r divides an O(1) difference by Δt = 1e-3: torques reach ~10³ N·m; rounding relative.
      EXPECT_LT((tau - expected).norm(), 1e-9 * std::max(1.0, expected.norm()))
          << name << " case " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(NakanishiPanda, NakanishiProperties,
                         ::testing::Values(TaskType::Position, TaskType::Pose),
                         [](const auto& info) { return std::string(typeName(info.param)); });

// The closed loop: the Panda from rest at the "ready" posture reaches a fixed pose target of the
// flange, reachable at q_ready + δq, under each law with the §6 gains (paperConfig). The plant is
// ABA with semi-implicit Euler at dt = Δt = 1 ms, coefficients refreshed every tick.
class NakanishiClosedLoop : public ::testing::TestWithParam<Law> {};

TEST_P(NakanishiClosedLoop, ReachesAFixedPoseTarget) {
  const Law& l = GetParam();
  const Model model = test::loadRobot("panda.urdf");
  const int frame = model.frameIndex("panda_link8");
  ASSERT_GE(frame, 0);
  VectorX q(7), dq(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  dq << 0.1, -0.1, 0.1, 0.1, -0.1, 0.1, 0.1;
  Data plant(model);
  forwardKinematics(model, plant, q + dq, VectorX::Zero(7));
  const TaskState target = measureTask(model, plant, frame);
  TaskReference ref;
  ref.p = target.p;
  ref.orientation = target.orientation;

  const ControllerConfig cfg = paperConfig(l, frame, TaskType::Pose, model.nv);
  auto c = l.make(model, cfg);
  VectorX v = VectorX::Zero(7), tau(7), step(7);
  c->reset(q, v);
  const double dt = cfg.servoPeriod, duration = 3.0;
  const int steps = static_cast<int>(std::round(duration / dt));
  double positionError0 = -1, orientationError0 = -1, positionError = 0, orientationError = 0;
  for (int k = 0; k < steps; ++k) {
    c->updateCoefficients(q, v);
    ASSERT_NE(c->computeTorque(q, v, ref, VectorX(), tau), ControlStatus::NonFinite) << k;
    positionError = (ref.p - c->taskState().p).norm();
    orientationError = quaternionError(ref.orientation, c->taskState().orientation).norm();
    if (k == 0) {
      positionError0 = positionError;
      orientationError0 = orientationError;
    }
    v += dt * aba(model, plant, q, v, tau);
    step = dt * v;
    integrate(model, q, step, q);
  }
  // The start is 0.11 m and |e_o| = 0.18 (0.35 rad) away; the slowest task poles (velocity laws:
  // K_p = 10 /s; acceleration and force laws: ζ ω_n = √50 / 2 ≈ 3.5 /s) shrink the error by e^-10
  // in 3 s, to ~5e-6 m; the bounds leave a factor ~20 for the null-space and discretisation
  // effects of each law.
  EXPECT_GT(positionError0, 0.1);
  EXPECT_GT(orientationError0, 0.1);
  EXPECT_LT(positionError, 1e-4) << l.name << ": e_p " << positionError0 << " -> "
                                 << positionError;  // [m]
  EXPECT_LT(orientationError, 1e-4) << l.name << ": |e_o| " << orientationError0 << " -> "
                                    << orientationError;  // |e_o| ≈ sin(angle / 2)
}

INSTANTIATE_TEST_SUITE_P(NakanishiPanda, NakanishiClosedLoop, ::testing::ValuesIn(laws()),
                         [](const auto& info) { return info.param.name; });

TEST(NakanishiControllers, NamesInThePapersOrder) {
  const Model model = test::loadRobot("panda.urdf");
  ControllerConfig cfg;
  cfg.frame = model.frameIndex("panda_link8");
  const std::vector<std::string> expected = {"vel_integration",  "vel_no_integration", "acc_hsu",
                                             "acc_simplified_m", "acc_simplified",     "gauss",
                                             "dyn_decoupling",   "dyn_decoupling_m"};
  ASSERT_EQ(laws().size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(laws()[k].make(model, cfg)->name(), expected[k]);
  }
}

TEST(NakanishiControllers, FloatingBaseGivesFiniteTorques) {
  // Not a target of these fixed-base laws, but a floating base must not break them: the posture
  // cost and joint stiffness skip the free joint, q_r integrates on SE(3).
  std::mt19937 rng(3);
  const Model model = test::randomTree(rng, 6, true);
  const int frame = static_cast<int>(model.frames.size()) - 1;
  for (const TaskType type : {TaskType::Position, TaskType::Pose}) {
    for (const Law& l : laws()) {
      ControllerConfig cfg = paperConfig(l, frame, type, model.nv);
      auto c = l.make(model, cfg);
      VectorX q = test::randomConfiguration(model, rng);
      VectorX v = test::randomVector(model.nv, rng, 0.1);
      c->reset(q, v);
      Data plant(model);
      forwardKinematics(model, plant, q, v);
      const TaskReference ref = randomReference(measureTask(model, plant, frame), rng);
      VectorX tau(model.nv), step(model.nv);
      for (int k = 0; k < 5; ++k) {
        c->updateCoefficients(q, v);
        EXPECT_NE(c->computeTorque(q, v, ref, VectorX(), tau), ControlStatus::NonFinite)
            << l.name << " " << typeName(type);
        EXPECT_TRUE(tau.allFinite()) << l.name;
        v += 1e-3 * aba(model, plant, q, v, tau);
        step = 1e-3 * v;
        integrate(model, q, step, q);
      }
    }
  }
}

}  // namespace
}  // namespace cosmos
